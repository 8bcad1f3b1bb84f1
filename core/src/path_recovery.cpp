#include "omnidwa/path_recovery.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "omnidwa/config/recovery_settings.hpp"
#include "omnidwa/supervisor.hpp"

namespace omnidwa {
namespace {

std::string fmt2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

std::vector<std::string> RecoveryParams::validate() const { return config::range_problems(*this, "recovery"); }

void StallRecovery::set_mission(const GlobalPath& mission) {
  mission_ = mission;
  followed_id_ = mission.id();
  detour_active_ = false;
  replan_at_m_ = kNever;
  ref_valid_ = false;
  last_stall_valid_ = false;
  next_attempt_ = 0;
  blocked_ = false;
  blocked_reason_.clear();
}

double StallRecovery::mission_arc(double p) const {
  if (!detour_active_) return p;
  if (p <= detour_length_m_) return stall_arc_m_;
  return rejoin_arc_m_ + (p - detour_length_m_);
}

bool StallRecovery::update(double t_s, const VehicleState& state, SupervisorOutput& out, PathRecovery* planner,
                           const DistanceQuery* static_map, const DistanceQuery* unknown, const ObservedSpace* observed,
                           GlobalPath& followed) {
  if (!params_.enabled || planner == nullptr || blocked_ || mission_.empty()) return false;
  record_trail(state.T_W_B);
  if (followed.id() != followed_id_) {  // not our splice: a path we do not know, follow it as is
    followed_id_ = followed.id();
    ref_valid_ = false;
  }
  if (!out.planned || out.state != SupervisorState::FollowPath || out.plan.status == PlanStatus::InvalidInput) {
    ref_valid_ = false;  // evading, at the goal, or no DWA this step: the clock restarts
    return false;
  }
  const double p = out.plan.progress_m;
  if (!ref_valid_ || p >= ref_progress_m_ + params_.trigger_progress_m) {
    ref_valid_ = true;
    ref_progress_m_ = p;
    ref_time_s_ = t_s;
  }
  // A detour seen only in part: re-planned from the edge of what the camera saw (not an attempt).
  if (detour_active_ && p >= replan_at_m_) {
    replan_at_m_ = kNever;
    std::string why;
    return try_detour(t_s, state, out, *planner, static_map, unknown, observed, stall_arc_m_, 0, true, followed, &why);
  }
  if (t_s - ref_time_s_ < params_.trigger_time_s) return false;
  ref_valid_ = false;

  const double s_stall = mission_arc(p);
  int k = 0;
  if (last_stall_valid_ && std::abs(s_stall - last_stall_arc_m_) <= params_.same_place_m) k = next_attempt_;
  last_stall_valid_ = true;
  last_stall_arc_m_ = s_stall;
  std::string reasons;
  for (; k < params_.max_attempts; ++k) {
    std::string why;
    if (try_detour(t_s, state, out, *planner, static_map, unknown, observed, s_stall, k, false, followed, &why)) return true;
    reasons += "attempt " + std::to_string(k + 1) + ": " + why + "; ";
  }
  if (!reasons.empty()) reasons.resize(reasons.size() - 2);
  blocked_ = true;
  blocked_reason_ = "blocked: no way past s=" + fmt2(s_stall) + " m of " + fmt2(mission_.length()) + " m after " +
                    std::to_string(params_.max_attempts) + " attempts" + (reasons.empty() ? "" : " (" + reasons + ")");
  return false;
}

void StallRecovery::record_trail(const Pose& T_W_B) {
  if (params_.retreat_max_m <= 0.0) return;
  if (!trail_.empty()) {
    const double d = (T_W_B.p_W - trail_.back().p_W).norm();
    if (d < kTrailSpacing) return;
    trail_length_m_ += d;
  }
  trail_.push_back(T_W_B);
  // Keep about twice the retreat length (the retreat is checked pose by pose against today's maps).
  std::size_t drop = 0;
  while (trail_.size() - drop > 2 && trail_length_m_ > 2.0 * params_.retreat_max_m + kTrailSpacing) {
    trail_length_m_ -= (trail_[drop + 1].p_W - trail_[drop].p_W).norm();
    ++drop;
  }
  if (drop > 0) trail_.erase(trail_.begin(), trail_.begin() + static_cast<std::ptrdiff_t>(drop));
}

bool StallRecovery::try_detour(double t_s, const VehicleState& state, SupervisorOutput& out, PathRecovery& planner,
                               const DistanceQuery* static_map, const DistanceQuery* unknown,
                               const ObservedSpace* observed, double s_stall, int k, bool replan,
                               GlobalPath& followed, std::string* why) {
  RecoveryRequest rq;
  rq.T_W_B = state.T_W_B;
  rq.path = &mission_;
  rq.stalled_at_m = s_stall;
  rq.attempt = k;
  rq.static_map = static_map;
  rq.unknown = unknown;
  rq.observed = observed;
  rq.params = &params_;
  // The trail without the current pose (it is the request's T_W_B); only for a stall.
  std::vector<Pose> trail = replan ? std::vector<Pose>{} : trail_;
  if (!trail.empty() && (trail.back().p_W - state.T_W_B.p_W).norm() < 1e-9) trail.pop_back();
  rq.trail = &trail;
  RecoveryResult r = planner.plan_detour(rq);
  if (!r.ok || r.detour.size() < 2) {
    *why = r.ok ? "a detour of fewer than 2 waypoints" : r.reason;
    return false;
  }
  std::vector<Waypoint> w = r.detour;
  for (std::size_t i = 0; i < mission_.size(); ++i)
    if (mission_.arc_length_at(i) > r.rejoin_arc_m + 1e-9) w.push_back(mission_.waypoints()[i]);
  double len = 0.0;
  for (std::size_t i = 1; i < r.detour.size(); ++i) len += (r.detour[i].p_W - r.detour[i - 1].p_W).norm();
  try {
    followed = GlobalPath(std::move(w));
  } catch (const std::invalid_argument& e) {
    *why = std::string("invalid detour (") + e.what() + ")";
    return false;
  }
  detour_length_m_ = len;
  detour_active_ = true;
  stall_arc_m_ = s_stall;
  rejoin_arc_m_ = r.rejoin_arc_m;
  followed_id_ = followed.id();
  next_attempt_ = k + 1;
  ref_valid_ = false;
  // Seen only in part (O_u on): re-plan before the vehicle reaches the unseen part.
  replan_at_m_ = r.observed_m + 1e-9 < len ? std::max(0.5 * r.observed_m, r.observed_m - 0.5) : kNever;
  ++detours_;
  Transition& tr = out.transitions_this_step.emplace_back();
  tr.from = tr.to = out.state;
  tr.reason = TransitionReason::Detour;
  tr.time_s = t_s;
  tr.detail = std::string("detour") + (replan ? " (re-planned at the edge of the observed space)" : "") + ": stalled at s=" + fmt2(s_stall) + " m of " + fmt2(mission_.length()) +
              " m; attempt " + std::to_string(k + 1) + " of " + std::to_string(params_.max_attempts) + ": " + r.reason;
  return true;
}

}  // namespace omnidwa
