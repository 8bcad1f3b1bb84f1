#pragma once
// Observed free space (issue 13, the braking rule): the last few depth frames, asked whether a
// point was seen to be free. A point p_W is observed free with margin m when some stored
// frame has it in front of the camera at depth z >= the camera's min range, projecting into
// the image (pixel (floor(u + 1/2), floor(v + 1/2)), depth_frame.hpp), and that pixel's depth
// d says its ray passed p_W and went on for at least m more:
//   d finite > 0   d > z + m            (a return beyond p and its margin);
//   kNoReturn      z + m <= max_range   (nothing within max range: free up to it);
//   kNoInfo        never (0, negative, NaN: nothing is known along the ray).
// The margin is along the ray (depth) only: the rule of exploration planners' "stop in known
// free space" at the resolution of one pixel per query point, not a swept-volume test.
//
// The frames are a ring buffer bounded by count (max_frames: the oldest is overwritten) and by
// age (max_age_s: add() and expire() drop frames older than that before the newest stamp /
// now). A moving obstacle may have entered space a frame saw free since it was taken: the age
// bound limits that window (O_u and the tracker cover what the camera sees now).
#include <cstddef>
#include <string>
#include <vector>

#include "omnidwa/depth_frame.hpp"

namespace omnidwa {

struct ObservedSpaceParams {
  std::size_t max_frames = 5;  //!< frames kept (>= 1)
  double max_age_s = 1.0;      //!< a frame older than this (vs the newest stamp / now) is dropped (> 0)
  //! Every problem, each naming the field and its value; empty when usable.
  std::vector<std::string> validate() const;
};

class ObservedSpace {
 public:
  //! Invalid params are reported by problems(); add() then refuses every frame.
  explicit ObservedSpace(ObservedSpaceParams params = {});

  //! Stores a copy of the frame's camera, pose and depth image (not its points), stamped
  //! stamp_s, then drops frames older than max_age_s before stamp_s. Returns false (nothing
  //! changes) when the params or the frame are invalid or stamp_s is not finite. Reuses the
  //! ring's buffers: no allocation once every slot has held an image of this size.
  bool add(const DepthFrame& frame, double stamp_s);
  //! Drops the frames with now_s - stamp > max_age_s; returns how many. Non-finite now: none.
  std::size_t expire(double now_s);
  //! See the file comment. False when no frame is stored or margin_m is not finite/negative.
  //! No allocation; O(frames).
  bool observed_free(const Vec3& p_W, double margin_m) const;
  void clear() { count_ = 0; }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  const ObservedSpaceParams& params() const { return params_; }
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  struct Frame {
    PinholeCamera camera;
    Pose T_C_W;  // world -> camera
    std::vector<double> depth_m;
    double stamp_s = 0.0;
  };
  const Frame& nth_newest(std::size_t k) const { return ring_[(head_ + ring_.size() - 1 - k) % ring_.size()]; }
  static bool frame_sees_free(const Frame& f, const Vec3& p_W, double margin_m);

  ObservedSpaceParams params_;
  std::vector<std::string> problems_;
  std::vector<Frame> ring_;  // max_frames slots
  std::size_t head_ = 0;     // the slot the next frame goes to
  std::size_t count_ = 0;    // stored frames: the count_ slots before head_
};

}  // namespace omnidwa
