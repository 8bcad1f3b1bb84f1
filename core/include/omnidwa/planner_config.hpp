#pragma once
// The planner's settings (PlannerConfig): the paper's parameters (section II) and every
// speed-up beyond it, each a named option. Defaults are what a user should fly with.
#include <string>
#include <vector>

#include "omnidwa/collision.hpp"
#include "omnidwa/cost_terms.hpp"
#include "omnidwa/global_path.hpp"
#include "omnidwa/sampler.hpp"

namespace omnidwa {

//! What the planner commands when no sampled command is collision-free (and what the
//! supervisor commands to brake). Window: the dynamic window's twist closest to zero (slows by
//! at most a * dt per cycle, the paper's dynamic window; the vehicle's own response lag makes
//! the real deceleration lower). Stop: the zero twist (hover), which the vehicle's controller
//! reaches at its own acceleration limits: the emergency brake a pilot expects.
enum class EmergencyBrake { Window, Stop };
const char* to_string(EmergencyBrake b);

struct PlannerConfig {
  double period_s = 0.2;       //!< planning period = dynamic-window dt (5 Hz, paper)
  double horizon_s = 1.0;      //!< rollout horizon H
  int poses_per_rollout = 10;  //!< K evenly spaced poses per rollout
  SamplerConfig sampler;
  CostWeights standard = CostWeights::standard_baseline();
  CostWeights agile = CostWeights::agile_default();
  bool agile_mode_enabled = true;         //!< eq. 9; off = always Standard weights
  //! Beyond the paper: Agile only while an O_u point lies within this distance of the vehicle
  //! (0 = the paper's rule, any |O_u| > 0). Lets the vehicle return to Standard weights (and
  //! so to its path orientation) once the obstacle is behind it, however long O_u remembers it.
  double agile_trigger_radius_m = 0.0;
  bool unknown_as_hard_constraint = true; //!< O_u points also invalidate rollouts (eq. 1)
  double field_radius_m = 2.0;            //!< r_field of eq. 7
  double clearance_min_distance_m = 0.05; //!< eq. 7 guard
  double path_window_behind_m = 0.5;      //!< C_path segment window around the progress point
  double path_window_ahead_m = 3.0;
  //! Cell of the C_path accelerator grid (path_distance.hpp; same costs bit for bit);
  //! 0 = the plain per-segment loop.
  double path_grid_cell_m = 0.1;
  PathTrackingParams path;
  //! Both early-outs on (same answers as the paper's per-sphere test, far fewer queries).
  CollisionOptions collision{.bounding_sphere_early_out = true, .rollout_bound_early_out = true};
  //! Branch and bound over the cost (beyond the paper; same command bit for bit): a sample
  //! whose partial J (the terms computed so far, summed in eq. 2's order) already exceeds the
  //! best J found so far in its chunk (seeded with the current and previous-best commands and chunk 0's best) cannot
  //! win, because every skipped term is >= 0 (C_face >= -1e-15, covered by a margin); it is
  //! dropped before its remaining terms, its full rollout and its collision test. Pruned samples
  //! are counted in PlanCounts::pruned and get no costs. Off when record_all_rollouts is on.
  bool prune_by_cost_bound = true;
  //! With prune_by_cost_bound (beyond the paper; same command bit for bit): two passes instead
  //! of one. Pass 1 computes for every sample its end pose and a lower bound L of J (C_goal,
  //! C_look exact; C_head and C_clear bounded below without acos or O_u scans). Pass 2 takes
  //! the samples in ascending L, in batches of a fixed size schedule, and evaluates each in full
  //! (rollout, C_path, eq. 1, eqs. 7-8) unless L already exceeds the best J found in earlier
  //! batches; once the smallest remaining L exceeds it, every remaining sample is pruned. The
  //! batches do not depend on the thread count, so neither do the command or the counts.
  //! false = the one-pass chunked pruning (each chunk prunes against its own running best).
  bool best_first = true;
  //! Beyond the paper (issue 16): eqs. 7 and 8 over an O_u of more than kSmallUnknownSet (256)
  //! points by a vectorised scan of the points in index order (CostContext::unknown_arrays:
  //! C_clear in 4 interleaved partial sums, C_face's lowest-index nearest point) instead of the
  //! KD-tree's radius search and nearest query. The terms' definition is unchanged; C_clear's
  //! sum differs in its last bits from the tree order's (paper_faithful() keeps this setting,
  //! so both evaluations sum alike). false = the KD-tree order (the behaviour before).
  bool unknown_linear_scan = true;
  //! With prune_by_cost_bound (beyond the paper; same command bit for bit): a sample that its
  //! bounds do not prune gets its exact C_clear and C_face first, and is pruned on the partial
  //! sum with them before its full rollout, C_path and eq. 1 (in Agile mode, where w_path is
  //! 0 by default, that partial sum is J itself). false = eqs. 7-8 last, after eq. 1.
  bool unknown_terms_first = true;
  //! With unknown_terms_first and an O_u of more than 256 points: before the exact C_clear, a
  //! second C_clear bound (UnknownCostBounds) over this many groups, with its second-order term
  //! (tighter; costs a few operations per group instead of one division per point) prunes first.
  //! 0 = none. Never changes a command.
  int unknown_fine_bound_groups = 64;
  int threads = 1;                 //!< evaluation threads (results identical for any count)
  //! Anytime budget [s] for evaluating rollouts (0 = none): when it runs out the planner stops
  //! and returns the best rollout found so far (PlanResult::deadline_hit, counts.evaluated).
  //! The sampler interleaves its stages, so every prefix is a fair sample. Results then depend
  //! on the machine's speed (not deterministic).
  double deadline_s = 0.0;
  bool record_all_rollouts = false;  //!< keep every rollout's costs for visualisation
  // Safety constraints beyond the paper (issue 13; docs/planner.md "Safety constraints").
  // Each only removes samples (a hard constraint like eq. 1), so the pruning stays exact.
  //! Tilt envelope [rad], per mode: the angle between the body z axis and world z must not
  //! exceed this at any of a rollout's K poses (PlanCounts::rejected_tilt). 0 = unlimited (the
  //! paper); else in (0, pi]. A start pose already beyond it: see docs/planner.md.
  double tilt_max_standard_rad = 35.0 * kPi / 180.0;
  double tilt_max_agile_rad = 35.0 * kPi / 180.0;
  //! Braking rule: with an ObservedSpace in Obstacles::observed, a command whose stopping
  //! segment (from the rollout's end pose and end velocity, at the acceleration limits, plus
  //! braking_latency_s of travel) leaves observed free space is rejected
  //! (PlanCounts::rejected_unobserved). Off = the paper.
  bool braking_rule = true;
  double braking_latency_s = 0.2;  //!< >= 0: travel at the end speed before braking starts
  //! Margin recovery: when the start pose is inside the inflation margin of O_obs or O_u (its
  //! bare spheres' clearance d < inflation_m, e.g. after braking short of a wall), this cycle's
  //! eq. 1 test uses the inflation max(0, d - 1 mm) instead, so commands that keep or increase
  //! the clearance stay feasible and the vehicle can back out; without it every rollout is
  //! rejected and the vehicle stays stuck. Off = the paper (PlanResult::margin_recovery).
  bool margin_recovery = true;
  EmergencyBrake emergency_brake = EmergencyBrake::Stop;
  //! The problems of the safety-constraint fields above (validate() includes them).
  double max_quaternion_norm_error = kQuatNormTolerance;  //!< state quaternion must have |norm - 1| <= this
  std::vector<std::string> validate() const;
  //! This configuration with every speed-up that the paper does not have turned off (per-sphere
  //! eq. 1 queries, the plain C_path loop, no cost-bound pruning): the faithful reference the
  //! benchmarks and exactness tests compare against. Same decisions as the original.
  PlannerConfig paper_faithful() const;
};

}  // namespace omnidwa
