#pragma once
// The descriptions (config/setting.hpp) of the planner's settings: PlannerConfig and its parts.
// The keys are the YAML keys of a scenario's `planner:` block.
#include "omnidwa/config/setting.hpp"
#include "omnidwa/cost_weights.hpp"
#include "omnidwa/planner_config.hpp"

namespace omnidwa {

//! The cap on planner.sampler.samples (1e7 ran out of memory). A scenario also caps
//! samples x poses_per_rollout at kMaxRolloutPoses (sim::ScenarioSpec::validate).
inline constexpr int kMaxSamples = 1000000;
//! Each rollout pose costs about 60 bytes in the planner's buffers: 1e7 poses ~ 0.6 GB.
inline constexpr double kMaxRolloutPoses = 1e7;

template <class V>
void describe(SamplerConfig& c, V& v) {
  v.choice("kind", c.kind, {{"adaptive", SamplerKind::Adaptive}, {"uniform", SamplerKind::Uniform}},
           "adaptive (exploration / focused / boundary, paper II-A) or uniform (the baseline)");
  v.integer("samples", c.samples, config::Range::in(1, kMaxSamples), "", "N, the sampled commands (2 fixed ones come on top)");
  // The ratios and sigma only matter (and are only checked) for the adaptive sampler.
  const config::Range ratio = c.kind == SamplerKind::Adaptive ? config::Range::in(0.0, 1.0) : config::Range::none();
  v.number("exploration_ratio", c.exploration_ratio, ratio, "", "e_r (adaptive; e_r + f_r + b_r = 1)");
  v.number("focused_ratio", c.focused_ratio, ratio, "", "f_r (adaptive)");
  v.number("boundary_ratio", c.boundary_ratio, ratio, "", "b_r (adaptive)");
  v.number("focused_sigma", c.focused_sigma,
           c.kind == SamplerKind::Adaptive ? config::Range::positive() : config::Range::none(), "",
           "focused-search std dev as a fraction of each axis's window width (adaptive)");
  v.flag("parallel_streams", c.parallel_streams,
         "per-sample random streams (any thread count, same samples); false = one sequential mt19937_64");
}

template <class V>
void describe(CostWeights& w, V& v) {
  for (const auto& t : kCostTerms) v.number(t.name, w.*t.weight, config::Range::in(0.0, 1e9), "", t.meaning);
}

template <class V>
void describe(PathTrackingParams& c, V& v) {
  v.number("goal_distance_m", c.goal_distance_m, config::Range::positive_at_most(1e4), "m", "local goal: this far ahead of the progress point");
  v.integer("lookahead_waypoints", c.lookahead_waypoints, config::Range::in(0, 1e6), "", "p_look: waypoint index offset ahead");
  v.number("search_ahead_m", c.search_ahead_m, config::Range::positive_at_most(1e4), "m", "progress may advance at most this far per update");
  v.number("goal_tolerance_m", c.goal_tolerance_m, config::Range::positive(), "m", "goal reached: position within this of the last waypoint");
  v.angle_deg("goal_tolerance_deg", c.goal_tolerance_rad, config::Range::positive(), "... and orientation within this angle");
}

template <class V>
void describe(PlannerConfig& c, V& v) {
  using config::Range;
  v.number("period_s", c.period_s, Range::in(1e-3, 1.0), "s", "planning period = dynamic-window dt");
  v.number("horizon_s", c.horizon_s, Range::positive_at_most(60.0), "s", "rollout horizon H");
  v.integer("poses_per_rollout", c.poses_per_rollout, Range::in(1, 1000), "", "K evenly spaced poses per rollout");
  v.integer("threads", c.threads, Range::in(1, 256), "", "evaluation threads (results identical for any count)");
  v.number("deadline_s", c.deadline_s, Range::in(0.0, 10.0), "s", "anytime budget for evaluating rollouts (0 = none; not deterministic)");
  v.flag("agile_mode", c.agile_mode_enabled, "eq. 9: Agile weights while O_u is non-empty; false = always Standard");
  v.number("agile_trigger_radius_m", c.agile_trigger_radius_m, Range::non_negative(), "m",
           "Agile only while an O_u point lies within this distance (0 = any O_u point, the paper's rule)");
  v.flag("unknown_as_hard_constraint", c.unknown_as_hard_constraint, "O_u points also invalidate rollouts (eq. 1)");
  v.number("field_radius_m", c.field_radius_m, Range::positive(), "m", "r_field of eq. 7");
  v.number("clearance_min_distance_m", c.clearance_min_distance_m, Range::positive(), "m", "eq. 7 guard");
  v.number("path_window_behind_m", c.path_window_behind_m, Range::non_negative(), "m", "C_path segment window behind the progress point");
  v.number("path_window_ahead_m", c.path_window_ahead_m, Range::positive(), "m", "C_path segment window ahead of the progress point");
  v.number("path_grid_cell_m", c.path_grid_cell_m, Range::non_negative(), "m", "cell of the C_path accelerator grid (same costs); 0 = plain loop");
  v.flag("prune_by_cost_bound", c.prune_by_cost_bound, "branch and bound over J (same command); false = score all");
  v.flag("best_first", c.best_first, "bound every sample first, evaluate in ascending bound; false = one pass per chunk");
  v.flag("unknown_linear_scan", c.unknown_linear_scan,
         "eqs. 7-8 over more than 256 O_u points by a vectorised scan in point order; false = KD-tree order");
  v.flag("unknown_terms_first", c.unknown_terms_first,
         "pruning: exact C_clear and C_face before the rollout and eq. 1 (same command); false = last");
  v.integer("unknown_fine_bound_groups", c.unknown_fine_bound_groups, Range::in(0, 64), "",
            "pruning: groups of the finer C_clear bound tried before the exact terms (0 = none; same command)");
  v.flag("record_all_rollouts", c.record_all_rollouts, "keep every rollout's costs for visualisation (turns pruning off)");
  v.number("max_quaternion_norm_error", c.max_quaternion_norm_error, Range::positive(), "",
           "the state quaternion must have |norm - 1| <= this");
  v.angle_deg("tilt_max_standard_deg", c.tilt_max_standard_rad, Range::in(0.0, 180.0),
              "beyond the paper: Standard mode's largest tilt of body z from world z on a rollout pose; 0 = unlimited");
  v.angle_deg("tilt_max_agile_deg", c.tilt_max_agile_rad, Range::in(0.0, 180.0), "... the same in Agile mode");
  v.flag("braking_rule", c.braking_rule,
         "beyond the paper: reject a command whose stopping segment leaves the space the camera saw free");
  v.number("braking_latency_s", c.braking_latency_s, Range::in(0.0, 10.0), "s",
           "braking rule: travel at the end speed before braking starts");
  v.flag("margin_recovery", c.margin_recovery,
         "beyond the paper: inside the inflation margin, test eq. 1 with the start's own clearance so the vehicle can back out");
  v.choice("emergency_brake", c.emergency_brake, {{"window", EmergencyBrake::Window}, {"stop", EmergencyBrake::Stop}},
           "no collision-free command (and supervisor braking): window = the dynamic window's twist closest to zero "
           "(the paper's window), stop = the zero twist (hover at the controller's limits)");
  v.group("sampler", c.sampler, "the sampler (SamplerConfig)");
  v.section("weights", "the weights of eq. 2 (one key per cost term)", [&](auto& w) {
    w.group("standard", c.standard, "Standard mode weights");
    w.group("agile", c.agile, "Agile mode weights");
  });
  v.group("path_tracking", c.path, "progress, local goal and look-ahead along the global path (PathTrackingParams)");
  v.section("collision", "collision-test early-outs (CollisionOptions; same answers)", [&](auto& s) {
    s.flag("bounding_sphere_early_out", c.collision.bounding_sphere_early_out,
           "test the inflated bounding sphere first; false = the paper's per-sphere test");
    s.flag("rollout_bound_early_out", c.collision.rollout_bound_early_out, "whole-rollout bound from the start clearance");
  });
}

}  // namespace omnidwa
