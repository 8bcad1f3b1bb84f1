#include "omnidwa/supervisor.hpp"
#include "omnidwa/config/reactive_settings.hpp"
#include "omnidwa/validation.hpp"

#include <cmath>
#include <cstdio>

#include "omnidwa/vehicle.hpp"  // format_number

namespace omnidwa {
namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// "threat id=3: t_cpa 0.50 s <= 2.00 s, d_miss 0.30 m < 0.83 m"
std::string risk_text(const ThreatMessage& th, const CpaResult& c, const EvasionParams& ep) {
  return "threat id=" + std::to_string(th.id) + ": t_cpa " + fmt("%.2f", c.t_cpa_s) + " s <= " +
         fmt("%.2f", ep.t_cpa_threshold_s) + " s, d_miss " + fmt("%.2f", c.d_miss_m) + " m < " +
         fmt("%.2f", c.risk_radius_m) + " m";
}

// "candidate 3 of 8 (+90 deg)"
std::string candidate_text(const EvasionPlan& p, int total) {
  const auto& c = p.candidates[static_cast<std::size_t>(p.chosen)];
  return "candidate " + std::to_string(p.chosen) + " of " + std::to_string(total) + " (" +
         fmt("%+.0f", c.angle_rad * 180.0 / kPi) + " deg)" + (p.partial ? "; " + p.message : "");
}

// The flown candidate's numbers, as fields of the transition.
void set_candidate(Transition& tr, const EvasionPlan& p, int total) {
  tr.threat_id = p.threat_id;
  tr.candidate = p.chosen;
  tr.candidates = total;
  tr.candidate_angle_deg = p.candidates[static_cast<std::size_t>(p.chosen)].angle_rad * 180.0 / kPi;
}

}  // namespace

const char* to_string(TransitionReason r) {
  switch (r) {
    case TransitionReason::ThreatAtRisk: return "threat_at_risk";
    case TransitionReason::NewThreat: return "new_threat";
    case TransitionReason::EvasionComplete: return "evasion_complete";
    case TransitionReason::EvasionCompleteNoThreat: return "evasion_complete_no_threat";
    case TransitionReason::EvasionAborted: return "evasion_aborted";
    case TransitionReason::GoalReached: return "goal_reached";
    case TransitionReason::LeftGoal: return "left_goal";
    case TransitionReason::Stalled: return "stalled";
    case TransitionReason::NewPath: return "new_path";
    case TransitionReason::Detour: return "detour";
    case TransitionReason::Blocked: return "blocked";
  }
  return "?";
}

const char* to_string(SupervisorState s) {
  switch (s) {
    case SupervisorState::FollowPath: return "follow_path";
    case SupervisorState::Evade: return "evade";
    case SupervisorState::GoalReached: return "goal_reached";
    case SupervisorState::Stalled: return "stalled";
  }
  return "?";
}

std::vector<std::string> SupervisorParams::validate() const {
  std::vector<std::string> p = config::range_problems(*this, "supervisor");
  for (auto& e : memory.validate("supervisor.memory.")) p.push_back(std::move(e));
  return p;
}


Supervisor::Supervisor(VehicleModel vehicle, PlannerConfig planner_config, EvasionParams evasion_params,
                       SupervisorParams params)
    : planner_(vehicle, std::move(planner_config)), evasion_(vehicle, evasion_params), params_(params) {
  problems_ = planner_.problems();
  for (const auto& e : evasion_.params().validate()) problems_.push_back(e);
  for (auto& e : params_.validate()) problems_.push_back(std::move(e));
}

void Supervisor::reset() {
  planner_.reset();
  state_ = SupervisorState::FollowPath;
  active_ = EvasionPlan{};
  stall_ref_valid_ = false;
  path_id_ = 0;
  last_mode_ = PlannerMode::Standard;
  last_evasion_valid_ = false;
}

// issue 14: stall recovery gave up.
void Supervisor::block(double now_s, const VehicleState& state, std::string detail, SupervisorOutput& out) {
  active_ = EvasionPlan{};
  Transition& tr = transition(out, SupervisorState::Stalled, TransitionReason::Blocked, std::move(detail), now_s);
  tr.has_blockage = true;
  tr.blockage = stall_window_.report(state.T_W_B.p_W);
  tr.detail += "; blocked by " + tr.blockage.text();
  out.command = brake(state);
  out.state = state_;
}

Transition& Supervisor::transition(SupervisorOutput& out, SupervisorState to, TransitionReason reason,
                                   std::string detail, double now_s) {
  Transition& tr = out.transitions_this_step.emplace_back();
  tr.from = state_;
  tr.to = to;
  tr.reason = reason;
  tr.detail = std::move(detail);
  tr.time_s = now_s;
  if (to == SupervisorState::FollowPath && state_ != SupervisorState::FollowPath) stall_ref_valid_ = false;
  state_ = to;
  return tr;
}

Twist Supervisor::brake(const VehicleState& s) const {
  return emergency_brake_command(planner_.config(),
                                 compute_dynamic_window(s.twist_B, planner_.vehicle().limits, planner_.config().period_s));
}

SupervisorOutput Supervisor::step(double now_s, const VehicleState& state, const GlobalPath& path,
                                  const Obstacles& obstacles, const std::vector<ThreatMessage>& threats, Rng& rng) {
  SupervisorOutput out;
  step(now_s, state, path, obstacles, threats, rng, out);
  return out;
}

void Supervisor::step(double now_s, const VehicleState& state, const GlobalPath& path, const Obstacles& obstacles,
                      const std::vector<ThreatMessage>& threats, Rng& rng, SupervisorOutput& out) {
  step(now_s, state, path, obstacles, obstacles, threats, rng, out);
}

void Supervisor::step(double now_s, const VehicleState& state, const GlobalPath& path, const Obstacles& obstacles,
                      const Obstacles& evasion_obstacles, const std::vector<ThreatMessage>& threats, Rng& rng,
                      SupervisorOutput& out) {
  out.command = Twist{};
  out.planned = false;
  out.evasion_evaluated = false;
  out.threat_index = -1;
  out.threats_at_risk = 0;
  out.threats_invalid = 0;
  out.transitions_this_step.clear();
  out.message.clear();
  auto finish = [&] {
    out.state = state_;
    out.mode = last_mode_;
  };

  // 1. Input check.
  if (!problems_.empty()) {
    out.message = "invalid supervisor configuration: " + problems_.front();
    return finish();
  }
  if (!std::isfinite(now_s) || !all_finite(state.T_W_B) || !all_finite(state.twist_B) ||
      std::abs(state.T_W_B.q_W_B.norm() - 1.0) > planner_.config().max_quaternion_norm_error) {
    out.message = "time or vehicle state is not finite (or the quaternion is not unit)";
    return finish();
  }

  // 2. CPA of every threat; the most urgent risky one, and the most urgent with another id.
  cpa_.resize(threats.size());
  int urgent = -1, urgent_other = -1;
  auto more_urgent = [&](int a, int b) {  // is a more urgent than b (b may be -1)?
    if (b < 0) return true;
    const CpaResult &ca = cpa_[static_cast<std::size_t>(a)], &cb = cpa_[static_cast<std::size_t>(b)];
    if (ca.t_cpa_s != cb.t_cpa_s) return ca.t_cpa_s < cb.t_cpa_s;
    if (ca.d_miss_m != cb.d_miss_m) return ca.d_miss_m < cb.d_miss_m;
    return a < b;
  };
  for (std::size_t i = 0; i < threats.size(); ++i) {
    if (!threats[i].is_valid()) {
      ++out.threats_invalid;
      cpa_[i] = {};
      continue;
    }
    cpa_[i] = evasion_.cpa(state.T_W_B, state.twist_B, threats[i], now_s);
    if (!cpa_[i].risk) continue;
    ++out.threats_at_risk;
    const int ii = static_cast<int>(i);
    if (more_urgent(ii, urgent)) urgent = ii;
    if (threats[i].id != active_.threat_id && more_urgent(ii, urgent_other)) urgent_other = ii;
  }

  // Threat memory: the last evasion's direction holds while its threat is in the set.
  if (last_evasion_valid_) {
    bool present = false;
    for (const auto& th : threats) present = present || (th.id == last_evasion_threat_id_ && th.is_valid());
    if (!present) last_evasion_valid_ = false;
  }
  auto plan_evasion = [&](int i) {
    const ThreatMessage& th = threats[static_cast<std::size_t>(i)];
    if (params_.threat_memory) {
      EvasionConstraints ec;
      ec.check_braking = true;
      if (last_evasion_valid_ && th.id == last_evasion_threat_id_) ec.keep_along_W = last_evasion_direction_W_;
      evasion_.plan(state.T_W_B, state.twist_B, th, now_s, evasion_obstacles.static_map, evasion_obstacles.unknown, ec,
                    out.evasion);
    } else {
      evasion_.plan(state.T_W_B, state.twist_B, th, now_s, evasion_obstacles.static_map, evasion_obstacles.unknown,
                    out.evasion);
    }
    out.evasion_evaluated = true;
    out.threat_index = i;
  };
  auto remember_evasion = [&] {
    if (!params_.threat_memory) return;
    last_evasion_valid_ = true;
    last_evasion_threat_id_ = active_.threat_id;
    last_evasion_direction_W_ = active_.direction_W;
  };
  auto aborted_text = [&](int i) {
    const auto& c = out.evasion.cpa;
    return "evasion aborted: all " + std::to_string(out.evasion.candidates.size()) + " candidates blocked (threat id=" +
           std::to_string(threats[static_cast<std::size_t>(i)].id) + ", t_cpa " + fmt("%.2f", c.t_cpa_s) +
           " s, d_miss " + fmt("%.2f", c.d_miss_m) + " m)";
  };
  auto set_aborted = [&](Transition& tr, int i) {
    tr.threat_id = threats[static_cast<std::size_t>(i)].id;
    tr.candidates = static_cast<int>(out.evasion.candidates.size());
  };
  auto evade_command = [&] {
    out.command = evasion_command(active_, state.T_W_B, now_s - evade_start_s_ + params_.evasion_lookahead_s);
  };

  // 3. Evade.
  if (state_ == SupervisorState::Evade) {
    const double elapsed = now_s - evade_start_s_;
    if (urgent_other >= 0) {
      plan_evasion(urgent_other);
      if (out.evasion.status == EvasionPlan::Status::Evade) {
        active_ = out.evasion;
        evade_start_s_ = now_s;
        remember_evasion();
        const int total = candidate_count(evasion_.params().candidate_step_rad);
        Transition& tr = transition(out, SupervisorState::Evade, TransitionReason::NewThreat,
                                    "new " + risk_text(threats[static_cast<std::size_t>(urgent_other)], out.evasion.cpa,
                                                       evasion_.params()) +
                                        "; re-planned along " + candidate_text(out.evasion, total),
                                    now_s);
        set_candidate(tr, out.evasion, total);
        evade_command();
        return finish();
      }
      if (out.evasion.status == EvasionPlan::Status::Aborted) {
        active_ = EvasionPlan{};
        set_aborted(transition(out, SupervisorState::FollowPath, TransitionReason::EvasionAborted,
                               aborted_text(urgent_other), now_s),
                    urgent_other);
        planner_.reset();
        out.command = brake(state);
        return finish();
      }
      // NoThreat / InvalidInput cannot follow a risky CPA of a valid message; keep evading.
    }
    const bool done = elapsed >= active_.duration_s;
    const bool early = !done && elapsed >= params_.evasion_min_duration_s && urgent < 0;
    if (!done && !early) {
      evade_command();
      return finish();
    }
    transition(out, SupervisorState::FollowPath,
               early ? TransitionReason::EvasionCompleteNoThreat : TransitionReason::EvasionComplete,
               early ? "evasion complete: no threat at risk after " + fmt("%.2f", elapsed) + " s"
                     : "evasion complete after " + fmt("%.2f", elapsed) + " s",
               now_s);
    active_ = EvasionPlan{};
    planner_.reset();
    // The remaining threats were assessed for the current state: fall through to step 4.
  }

  // 4. A threat at risk pre-empts path following.
  if (urgent >= 0) {
    plan_evasion(urgent);
    if (out.evasion.status == EvasionPlan::Status::Evade) {
      active_ = out.evasion;
      evade_start_s_ = now_s;
      remember_evasion();
      const int total = candidate_count(evasion_.params().candidate_step_rad);
      Transition& tr = transition(out, SupervisorState::Evade, TransitionReason::ThreatAtRisk,
                                  risk_text(threats[static_cast<std::size_t>(urgent)], out.evasion.cpa, evasion_.params()) +
                                      "; evading along " + candidate_text(out.evasion, total),
                                  now_s);
      set_candidate(tr, out.evasion, total);
      evade_command();
      return finish();
    }
    if (out.evasion.status == EvasionPlan::Status::Aborted) {
      set_aborted(transition(out, state_, TransitionReason::EvasionAborted, aborted_text(urgent), now_s), urgent);
      out.command = brake(state);
      return finish();
    }
  }

  // 5. Stalled: brake until a new path arrives.
  if (state_ == SupervisorState::Stalled) {
    if (path.id() == path_id_) {
      out.command = brake(state);
      return finish();
    }
    transition(out, SupervisorState::FollowPath, TransitionReason::NewPath, "new path", now_s);
  }

  // 6. The DWA.
  if (path.id() != path_id_) {
    path_id_ = path.id();
    stall_ref_valid_ = false;
  }
  planner_.plan(state, path, obstacles, rng, out.plan);
  out.planned = true;
  out.command = out.plan.command;
  if (out.plan.status == PlanStatus::InvalidInput) {
    out.message = "planner: " + out.plan.message;
    return finish();
  }
  last_mode_ = out.plan.mode;
  if (state_ == SupervisorState::GoalReached) {
    if (out.plan.status != PlanStatus::GoalReached)
      transition(out, SupervisorState::FollowPath, TransitionReason::LeftGoal,
                 std::string("left the goal tolerance (planner status ") + to_string(out.plan.status) + ")", now_s);
    return finish();
  }
  if (out.plan.status == PlanStatus::GoalReached) {
    transition(out, SupervisorState::GoalReached, TransitionReason::GoalReached,
               "goal reached: progress " + fmt("%.2f", out.plan.progress_m) + " m of " + fmt("%.2f", path.length()) +
                   " m",
               now_s);
    return finish();
  }
  // Stall detection on the planner's (monotonic) path progress.
  const double p = out.plan.progress_m;
  const bool progressed = !stall_ref_valid_ || p >= stall_ref_progress_m_ + params_.stall_progress_m;
  if (progressed) {
    stall_ref_valid_ = true;
    stall_ref_progress_m_ = p;
    stall_ref_time_s_ = now_s;
    stall_window_.reset();
  }
  stall_window_.add(out.plan.counts, p);
  if (!progressed && now_s - stall_ref_time_s_ >= params_.stall_time_s) {
    Transition& tr = transition(out, SupervisorState::Stalled, TransitionReason::Stalled,
               "stalled: progress grew " + fmt("%.3f", p - stall_ref_progress_m_) + " m in " +
                   fmt("%.1f", now_s - stall_ref_time_s_) + " s (needs " + fmt("%.3f", params_.stall_progress_m) +
                   " m)",
               now_s);
    tr.has_blockage = true;
    tr.blockage = stall_window_.report(state.T_W_B.p_W);
    tr.detail += "; blocked by " + tr.blockage.text();
    out.command = brake(state);
  }
  finish();
}

}  // namespace omnidwa
