#pragma once
// The rollouts of one planning cycle worth logging (the scenario's log.rollouts = K,
// docs/log.md): the chosen rollout, the K best others and up to K rejected ones, each with its
// poses, J and per-term costs or its rejection reason. Planner::log_rollouts fills it after
// plan() from the planner's buffers, without changing the planner's state (the command is the
// same with or without it) and reusing the buffers (no allocation once they have grown).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "omnidwa/cost_weights.hpp"
#include "omnidwa/geometry.hpp"
#include "omnidwa/sampler.hpp"

namespace omnidwa {

//! Why a rollout is invalid (the counts.rejected_* of the cycle record, one each).
enum class RolloutRejection : std::uint8_t {
  None,        //!< valid
  StaticMap,   //!< eq. 1 against O_obs
  Unknown,     //!< eq. 1 against O_u (valid against O_obs)
  Tilt,        //!< beyond the tilt envelope (planner.tilt_max_*_deg; tested before eq. 1)
  Unobserved,  //!< its stopping segment leaves the observed free space (planner.braking_rule)
};
//! "none", "static", "unknown", "tilt", "unobserved" (the suffixes of counts.rejected_*).
const char* to_string(RolloutRejection r);

enum class LoggedRolloutKind : std::uint8_t { Chosen, Best, Rejected };
const char* to_string(LoggedRolloutKind k);  //!< "chosen", "best", "rejected"

struct LoggedRollout {
  LoggedRolloutKind kind = LoggedRolloutKind::Chosen;
  std::uint32_t sample = 0;  //!< index among the cycle's N + 2 samples (0 current, 1 previous best)
  SampleStage stage = SampleStage::Current;
  Twist twist_B;             //!< the sampled body twist
  double total = 0.0;        //!< J (eq. 2); NaN for a rejected rollout
  //! Raw C per term (CostTermId order); NaN where not computed: a rejected rollout, or a term
  //! of weight 0 of a rollout other than the chosen one (the planner skips those terms).
  std::array<double, kCostTermCount> costs{};
  std::array<double, kCostTermCount> weighted{};  //!< w * C (0 for a term of weight 0)
  RolloutRejection rejection = RolloutRejection::None;
  int first_collision_pose = -1;  //!< StaticMap / Unknown: index k of the first colliding pose; else -1
};

struct RolloutLog {
  std::size_t poses_per_rollout = 0;  //!< P: poses per rollout (pose k at t + (k + 1) H / P)
  double horizon_s = 0.0;             //!< H
  //! The chosen rollout first (when the cycle found one), then the best others by ascending
  //! (J, sample), then the rejected ones.
  std::vector<LoggedRollout> rollouts;
  std::vector<Pose> poses;  //!< rollouts.size() * P poses (W): rollout j's at [j P, (j + 1) P)
  void clear() {
    rollouts.clear();
    poses.clear();
  }
};

}  // namespace omnidwa
