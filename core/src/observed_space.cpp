#include "omnidwa/observed_space.hpp"
#include "omnidwa/config/reactive_settings.hpp"

#include <cmath>

#include "omnidwa/validation.hpp"

namespace omnidwa {

std::vector<std::string> ObservedSpaceParams::validate() const { return config::range_problems(*this, "observed_space"); }

ObservedSpace::ObservedSpace(ObservedSpaceParams params) : params_(params), problems_(params_.validate()) {
  if (problems_.empty()) ring_.resize(params_.max_frames);
}

bool ObservedSpace::add(const DepthFrame& frame, double stamp_s) {
  if (!problems_.empty() || !std::isfinite(stamp_s) || !frame.valid()) return false;
  Frame& f = ring_[head_];
  f.camera = frame.camera;
  const Quat q_C_W = frame.T_W_C.q_W_B.normalized().conjugate();
  f.T_C_W = {q_C_W * (-frame.T_W_C.p_W), q_C_W};
  f.depth_m.assign(frame.depth_m.begin(), frame.depth_m.end());
  f.stamp_s = stamp_s;
  head_ = (head_ + 1) % ring_.size();
  if (count_ < ring_.size()) ++count_;
  expire(stamp_s);
  return true;
}

std::size_t ObservedSpace::expire(double now_s) {
  if (!std::isfinite(now_s)) return 0;
  // The oldest frames are the first of the stored run; drop them while too old. (Stamps need
  // not be monotonic: an out-of-order frame in the middle stays until it is the oldest.)
  std::size_t dropped = 0;
  while (count_ > 0 && now_s - nth_newest(count_ - 1).stamp_s > params_.max_age_s) {
    --count_;
    ++dropped;
  }
  return dropped;
}

bool ObservedSpace::frame_sees_free(const Frame& f, const Vec3& p_W, double margin_m) {
  const Vec3 p_C = f.T_C_W.transform(p_W);
  const double z = p_C.z();
  if (!(z >= f.camera.min_range_m) || !(z > 0.0)) return false;
  const double u = std::floor(f.camera.u_of(p_C) + 0.5), v = std::floor(f.camera.v_of(p_C) + 0.5);
  if (!(u >= 0.0 && v >= 0.0 && u < f.camera.width_px && v < f.camera.height_px)) return false;
  const double d = f.depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(f.camera.width_px) +
                             static_cast<std::size_t>(u)];
  if (!(d > 0.0)) return false;  // kNoInfo, negative, NaN
  if (d == DepthFrame::kNoReturn) return z + margin_m <= f.camera.max_range_m;
  return d > z + margin_m;
}

bool ObservedSpace::observed_free(const Vec3& p_W, double margin_m) const {
  if (!std::isfinite(margin_m) || margin_m < 0.0 || !all_finite(p_W)) return false;
  for (std::size_t k = 0; k < count_; ++k)  // newest first: the likeliest to see p
    if (frame_sees_free(nth_newest(k), p_W, margin_m)) return true;
  return false;
}

}  // namespace omnidwa
