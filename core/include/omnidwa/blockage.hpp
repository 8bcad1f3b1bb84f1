#pragma once
// Why the vehicle stopped making progress (issue 17, point 5): where it was, and what the
// DWA's rejected samples hit over the cycles since its path progress last grew. Attached to the
// supervisor's Stalled and Blocked transitions (Transition::blockage), written to the log
// (transition.blockage.*) and to summary.json ("stop"), and printed by `omnidwa run`.
//
// blocked_by is the constraint that rejected the most samples over the window (ties in the
// order below); None when no sample was rejected (every move was free, none made progress: a
// local minimum of the cost, not an obstacle across every move). `feasible` > 0 with a
// blocked_by other than None means moves existed, but the ones that would progress hit it.
#include <cstddef>

#include "omnidwa/geometry.hpp"
#include "omnidwa/planner.hpp"

namespace omnidwa {

enum class BlockedBy { None, StaticMap, UnknownObstacles, TiltEnvelope, UnobservedSpace };
//! "none", "static_map", "unknown_obstacles", "tilt_envelope", "unobserved_space"
const char* to_string(BlockedBy b);

struct Blockage {
  Vec3 p_W = Vec3::Zero();     //!< vehicle position at the transition (W)
  double arc_length_m = 0.0;   //!< progress along the followed path at the last DWA cycle
  std::size_t cycles = 0;      //!< DWA cycles summed below (since progress last grew)
  std::size_t sampled = 0;     //!< sums over those cycles (PlanCounts)
  std::size_t feasible = 0;
  std::size_t rejected_static = 0;
  std::size_t rejected_unknown = 0;
  std::size_t rejected_tilt = 0;
  std::size_t rejected_unobserved = 0;
  BlockedBy blocked_by = BlockedBy::None;
  //! e.g. "the static map (11164 of 11164 rejected samples; 4 feasible per cycle over 51 cycles); at
  //! (3.57, 0.03, 1.50), s = 3.58 m" (escape/box_centred with recovery off)
  std::string text() const;
};

//! The running sums the supervisor keeps between progress events.
class BlockageWindow {
 public:
  void reset() { sums_ = Blockage{}; }
  //! One DWA cycle's counts and path progress.
  void add(const PlanCounts& c, double progress_m);
  //! The window so far, at position p_W, with blocked_by decided.
  Blockage report(const Vec3& p_W) const;

 private:
  Blockage sums_;
};

}  // namespace omnidwa
