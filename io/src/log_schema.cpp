#include "omnidwa/io/log_schema.hpp"

#include <cmath>
#include <vector>

#include "omnidwa/cost_weights.hpp"

namespace omnidwa::io {
namespace {

Json pose_json(const Pose& T) {
  Json j;
  j.set("p", std::vector<double>{T.p_W.x(), T.p_W.y(), T.p_W.z()});
  j.set("q", std::vector<double>{T.q_W_B.w(), T.q_W_B.x(), T.q_W_B.y(), T.q_W_B.z()});
  return j;
}

std::vector<double> twist_vec(const Twist& t) {
  const auto a = t.to_array();
  return {a.begin(), a.end()};
}

std::vector<double> vec3(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The optional geometry (rollout poses, the O_u sample) is rounded: positions to 1 mm,
// quaternion components to 1e-4 (a third of the size; docs/log.md).
// (x * per) / per: the double nearest a multiple of 1/per, so its shortest text is short.
double round_to(double x, double per) { return std::round(x * per) / per; }
constexpr double kPositionUnit = 1e3, kQuatUnit = 1e4;  // per metre, per unit

Json cost_terms_json(const std::array<double, kCostTermCount>& a) {
  Json j;
  for (int k = 0; k < kCostTermCount; ++k) j.set(to_string(static_cast<CostTermId>(k)), a[k]);
  return j;
}

Json rollouts_json(const RolloutLog& log) {
  Json a = Json::array();
  const std::size_t P = log.poses_per_rollout;
  std::vector<double> p, q;
  for (std::size_t j = 0; j < log.rollouts.size(); ++j) {
    const LoggedRollout& r = log.rollouts[j];
    Json e;
    e.set("kind", to_string(r.kind));
    e.set("sample", static_cast<std::size_t>(r.sample));
    e.set("stage", to_string(r.stage));
    e.set("twist", twist_vec(r.twist_B));
    if (r.kind == LoggedRolloutKind::Rejected) {
      e.set("reason", to_string(r.rejection));
      if (r.first_collision_pose >= 0) e.set("first_collision_pose", r.first_collision_pose);
    } else {
      e.set("total_cost", r.total);
      e.set("costs", cost_terms_json(r.costs));
      e.set("weighted", cost_terms_json(r.weighted));
    }
    p.clear();
    q.clear();
    for (std::size_t k = 0; k < P; ++k) {
      const Pose& T = log.poses[j * P + k];
      for (int d = 0; d < 3; ++d) p.push_back(round_to(T.p_W[d], kPositionUnit));
      for (double c : {T.q_W_B.w(), T.q_W_B.x(), T.q_W_B.y(), T.q_W_B.z()}) q.push_back(round_to(c, kQuatUnit));
    }
    e.set("p", p);
    e.set("q", q);
    a.push(e);
  }
  return a;
}

}  // namespace

Json transition_json(const Transition& tr) {
  Json j;
  j.set("t", tr.time_s);
  j.set("transition.from", to_string(tr.from));
  j.set("transition.to", to_string(tr.to));
  j.set("transition.reason", to_string(tr.reason));
  j.set("transition.detail", tr.detail);
  if (tr.threat_id >= 0) j.set("transition.threat_id", tr.threat_id);
  if (tr.candidate >= 0) {
    j.set("transition.candidate", tr.candidate);
    j.set("transition.candidate_angle_deg", tr.candidate_angle_deg);
  }
  if (tr.candidates >= 0) j.set("transition.candidates", tr.candidates);
  if (tr.has_blockage) j.set("transition.blockage", blockage_json(tr.blockage));
  return j;
}

Json blockage_json(const Blockage& b) {
  Json j;
  j.set("blocked_by", to_string(b.blocked_by));
  j.set("position", std::vector<double>{b.p_W.x(), b.p_W.y(), b.p_W.z()});
  j.set("arc_length_m", b.arc_length_m);
  j.set("cycles", b.cycles);
  j.set("sampled", b.sampled);
  j.set("feasible", b.feasible);
  j.set("rejected_static", b.rejected_static);
  j.set("rejected_unknown", b.rejected_unknown);
  j.set("rejected_tilt", b.rejected_tilt);
  j.set("rejected_unobserved", b.rejected_unobserved);
  j.set("text", b.text());
  return j;
}

std::string transition_text(const Transition& tr) {
  return std::string(to_string(tr.from)) + " -> " + to_string(tr.to) + ": " + tr.detail;
}

Json cycle_json(const CycleRecord& c) {
  const SupervisorOutput& out = c.out;
  const PlanResult& plan = out.plan;
  Json r;
  r.set("t", c.t);
  r.set("pose", pose_json(c.state.T_W_B));
  r.set("twist", twist_vec(c.state.twist_B));
  r.set("command", twist_vec(out.command));
  if (c.relevant_unknown_points) {
    r.set("facing.relevant_points", *c.relevant_unknown_points);
    r.set("facing.axis", std::vector<double>{c.facing_axis_W.x(), c.facing_axis_W.y(), c.facing_axis_W.z()});
  }
  r.set("state", to_string(out.state));
  r.set("mode", to_string(out.mode));
  r.set("status", out.planned ? to_string(plan.status) : "not_planned");
  if (out.planned) {
    for (int k = 0; k < kCostTermCount; ++k) {
      const std::string name = to_string(static_cast<CostTermId>(k));
      r.set("costs." + name, plan.best_costs[k]);
      r.set("weighted." + name, plan.best_weighted[k]);
    }
    r.set("total_cost", plan.best_total);
    r.set("counts.sampled", plan.counts.sampled);
    r.set("counts.rejected_static", plan.counts.rejected_static);
    r.set("counts.rejected_unknown", plan.counts.rejected_unknown);
    r.set("counts.rejected_tilt", plan.counts.rejected_tilt);
    r.set("counts.rejected_unobserved", plan.counts.rejected_unobserved);
    r.set("counts.pruned", plan.counts.pruned);
    r.set("counts.feasible", plan.counts.feasible);
    r.set("progress_m", plan.progress_m);
    r.set("local_goal", vec3(plan.local_goal.p_W));
    r.set("window_vx", std::vector<double>{plan.window.lo[0], plan.window.hi[0]});
    if (!plan.message.empty()) r.set("message", plan.message);
  }
  if (out.evasion_evaluated) {
    r.set("evasion.status", to_string(out.evasion.status));
    r.set("evasion.chosen", out.evasion.chosen);
    r.set("evasion.t_cpa_s", out.evasion.cpa.t_cpa_s);
    r.set("evasion.d_miss_m", out.evasion.cpa.d_miss_m);
    Json cands = Json::array();
    for (const auto& cand : out.evasion.candidates)
      cands.push(Json()
                     .set("direction", vec3(cand.direction_W))
                     .set("collision_free", cand.collision_free)
                     .set("first_colliding_sample", cand.first_colliding_sample));
    r.set("evasion.candidates", cands);
  }
  r.set("threats", c.threats);
  r.set("unknown_points", c.unknown_points);
  r.set("planning_time_ms", c.planning_time_s * 1e3);
  if (c.disturbance_W) r.set("disturbance_mps", vec3(*c.disturbance_W));
  if (c.cross_track_m) r.set("cross_track_m", *c.cross_track_m);
  if (c.clearance_m) r.set("clearance_m", *c.clearance_m);
  r.set("local_map_points", c.local_map_points);
  if (!c.rollouts.rollouts.empty()) {
    r.set("lookahead", vec3(plan.lookahead_point));
    r.set("rollouts_horizon_s", c.rollouts.horizon_s);
    r.set("rollouts", rollouts_json(c.rollouts));
  }
  if (c.unknown_sample_stride > 0) {
    std::vector<double> u;
    u.reserve(3 * c.unknown_sample_W.size());
    for (const Vec3& x : c.unknown_sample_W)
      for (int d = 0; d < 3; ++d) u.push_back(round_to(x[d], kPositionUnit));
    r.set("unknown_sample_stride", c.unknown_sample_stride);
    r.set("unknown_sample", u);
  }
  if (c.threat_messages_logged) {
    Json a = Json::array();
    for (const ThreatMessage& m : c.threat_messages)
      a.push(Json()
                 .set("id", m.id)
                 .set("p", vec3(m.p_W))
                 .set("v", vec3(m.v_W))
                 .set("stamp_s", m.stamp_s)
                 .set("radius_m", m.radius_m));
    r.set("threat_messages", a);
  }
  return r;
}

void write_cycle(JsonLinesWriter& log, const CycleRecord& c) {
  for (const auto& tr : c.out.transitions_this_step) log.write(transition_json(tr));
  log.write(cycle_json(c));
}

}  // namespace omnidwa::io
