#pragma once
// Threat memory (issue 13, deliverable 4; beyond the paper): a threat, once tracked or
// reported, keeps its predicted state and its avoidance volume until it is observed gone or
// its prediction leaves the local box around the vehicle, so the supervisor and the return to
// path following still plan against a threat the camera or the tracker has lost.
//
//   prediction   constant velocity from the last message: p(t) = p_W + (t - stamp_s) v_W
//                (a remembered message is handed on unchanged, with its old stamp: the CPA's
//                latency compensation is exactly this prediction);
//   kept until   (a) observed gone: a depth frame (observe()) sees through the predicted
//                    sphere: the bounding cube of the sphere (radius + volume_margin_m) around
//                    p(frame stamp) projects wholly into the image, every corner at depth >=
//                    the camera's min range, its far corner + gone_margin_m < max range, and
//                    every pixel of its projected rectangle holds a depth > far corner depth +
//                    gone_margin_m (kNoReturn passes, kNoInfo never); a message reported in the
//                    last update() is never dropped this way;
//                (b) superseded: a remembered (not reported) threat whose prediction is within
//                    the sum of the two radii of a reported threat with another id (the
//                    tracker re-acquired it under a new id);
//                (c) its prediction leaves the box p_vehicle +- local_box_half_extent_m (on
//                    some world axis);
//   volume       volume_points(): the predicted centre over [now, now + horizon], sampled at
//                most point_spacing_m apart, each sample the shell of a sphere of radius
//                radius_m + volume_margin_m (a Fibonacci lattice, about point_spacing_m
//                apart), shell points strictly inside a neighbouring sample's sphere left
//                out. The stack adds them to the set the planner checks with eq. 1.
// Messages without an id (id < 0) are passed on but not remembered: the memory keys by id.
// Invalid messages are passed on unchanged (the supervisor counts and skips them).
#include <cstddef>
#include <string>
#include <vector>

#include "omnidwa/depth_frame.hpp"
#include "omnidwa/evasion.hpp"

namespace omnidwa {

struct ThreatMemoryParams {
  double local_box_half_extent_m = 5.0;  //!< a prediction outside vehicle +- this is dropped
  double point_spacing_m = 0.1;          //!< spacing of the avoidance volume's points
  double volume_margin_m = 0.05;         //!< added to the threat's radius (volume, gone test)
  double gone_margin_m = 0.1;            //!< a pixel must see this far past the far side
  //! Every problem, naming prefix + field and the value.
  std::vector<std::string> validate(const std::string& prefix = "threat_memory.") const;
};

struct RememberedThreat {
  ThreatMessage last;        //!< the last message (p, v at its stamp)
  double last_reported_s = 0.0;  //!< time of the update() that last reported it
  bool reported = false;     //!< in the source's set of the last update()
};

//! p_W + (t_s - stamp_s) v_W.
inline Vec3 predicted_position(const ThreatMessage& m, double t_s) { return m.p_W + (t_s - m.stamp_s) * m.v_W; }

class ThreatMemory {
 public:
  explicit ThreatMemory(ThreatMemoryParams params = {});

  //! One cycle at now_s: merges the source's set (a valid message with id >= 0 replaces the
  //! remembered one of its id), drops superseded entries and those whose prediction at now_s
  //! leaves the box around p_vehicle_W, and writes the supervisor's set into `out`: the
  //! source's messages in their order, then the remembered-only ones by ascending id.
  void update(double now_s, const std::vector<ThreatMessage>& reported, const Vec3& p_vehicle_W,
              std::vector<ThreatMessage>& out);
  //! Drops the remembered-only entries `frame` sees through at stamp_s (see the file
  //! comment); returns how many. Nothing for an invalid frame or a non-finite stamp.
  std::size_t observe(const DepthFrame& frame, double stamp_s);
  //! The avoidance volume of every entry over [now_s, now_s + horizon_s], appended to `out`.
  void volume_points(double now_s, double horizon_s, std::vector<Vec3>& out) const;

  const std::vector<RememberedThreat>& entries() const { return entries_; }  //!< by ascending id
  std::size_t size() const { return entries_.size(); }
  void clear() { entries_.clear(); }
  std::size_t dropped_gone() const { return dropped_gone_; }          //!< totals since construction
  std::size_t dropped_outside() const { return dropped_outside_; }
  std::size_t dropped_superseded() const { return dropped_superseded_; }
  const ThreatMemoryParams& params() const { return params_; }

 private:
  bool seen_through(const ThreatMessage& m, const DepthFrame& frame, double stamp_s) const;  // pyramid_ built

  ThreatMemoryParams params_;
  std::vector<RememberedThreat> entries_;
  DepthMinPyramid pyramid_;
  std::size_t dropped_gone_ = 0, dropped_outside_ = 0, dropped_superseded_ = 0;
};

}  // namespace omnidwa
