#include "omnidwa/depth_frame.hpp"

#include <algorithm>
#include <cmath>

#include "omnidwa/validation.hpp"
#include "simd_clones.hpp"

namespace omnidwa {
namespace {

constexpr int kMaxImageSide_px = 1 << 16;
constexpr int kMaxCellsPerAxis = 8;  // DepthMinPyramid: cells read per axis at most

bool finite_pos(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

bool PinholeCamera::valid() const {
  return width_px >= 1 && width_px <= kMaxImageSide_px && height_px >= 1 && height_px <= kMaxImageSide_px &&
         finite_pos(fx_px) && finite_pos(fy_px) && std::isfinite(cx_px) && std::isfinite(cy_px) &&
         std::isfinite(min_range_m) && min_range_m >= 0.0 && std::isfinite(max_range_m) &&
         max_range_m > min_range_m;
}

std::vector<std::string> PinholeCamera::validate() const {
  std::vector<std::string> p;
  const std::string side = std::to_string(kMaxImageSide_px);
  if (width_px < 1 || width_px > kMaxImageSide_px)
    p.push_back("camera.width_px must be in [1, " + side + "], got " + std::to_string(width_px));
  if (height_px < 1 || height_px > kMaxImageSide_px)
    p.push_back("camera.height_px must be in [1, " + side + "], got " + std::to_string(height_px));
  if (!finite_pos(fx_px)) p.push_back("camera.fx_px must be finite and > 0, got " + format_number(fx_px));
  if (!finite_pos(fy_px)) p.push_back("camera.fy_px must be finite and > 0, got " + format_number(fy_px));
  if (!std::isfinite(cx_px)) p.push_back("camera.cx_px must be finite, got " + format_number(cx_px));
  if (!std::isfinite(cy_px)) p.push_back("camera.cy_px must be finite, got " + format_number(cy_px));
  if (!std::isfinite(min_range_m) || min_range_m < 0.0)
    p.push_back("camera.min_range_m must be finite and >= 0, got " + format_number(min_range_m));
  if (!std::isfinite(max_range_m) || !(max_range_m > min_range_m))
    p.push_back("camera.max_range_m must be finite and > min_range_m (" + format_number(min_range_m) +
                "), got " + format_number(max_range_m));
  return p;
}

bool DepthFrame::valid() const {
  return camera.valid() && depth_m.size() == camera.pixel_count() && all_finite(T_W_C) &&
         std::abs(T_W_C.q_W_B.norm() - 1.0) <= kQuatNormTolerance;
}

std::vector<std::string> DepthFrame::validate() const {
  std::vector<std::string> p = camera.validate();
  if (camera.valid() && depth_m.size() != camera.pixel_count())
    p.push_back("depth_m must hold width_px * height_px = " + std::to_string(camera.pixel_count()) +
                " values, got " + std::to_string(depth_m.size()));
  if (!all_finite(T_W_C.p_W)) p.push_back("T_W_C.p_W must be finite, got " + format_vec(T_W_C.p_W));
  if (!all_finite(T_W_C.q_W_B) || !(std::abs(T_W_C.q_W_B.norm() - 1.0) <= kQuatNormTolerance))
    p.push_back("T_W_C.q_W_B must be a unit quaternion (|q| within " + format_number(kQuatNormTolerance) +
                " of 1), got |q| = " + format_number(T_W_C.q_W_B.norm()));
  return p;
}

std::size_t depth_image_from_points(const std::vector<Vec3>& points_W, DepthFrame& frame) {
  const PinholeCamera& cam = frame.camera;
  frame.depth_m.assign(cam.valid() ? cam.pixel_count() : 0, DepthFrame::kNoInfo);
  if (!cam.valid() || !all_finite(frame.T_W_C)) return 0;
  const Mat3 R_C_W = frame.T_W_C.q_W_B.normalized().toRotationMatrix().transpose();
  const Vec3 o = frame.T_W_C.p_W;
  std::size_t landed = 0;
  for (const Vec3& p : points_W) {
    if (!all_finite(p)) continue;
    const Vec3 c = R_C_W * (p - o);
    if (!(c.z() > 0.0)) continue;
    const double u = std::floor(cam.u_of(c) + 0.5), v = std::floor(cam.v_of(c) + 0.5);
    if (!(u >= 0.0 && u < cam.width_px && v >= 0.0 && v < cam.height_px)) continue;
    double& d = frame.depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(cam.width_px) +
                              static_cast<std::size_t>(u)];
    if (d == DepthFrame::kNoInfo || c.z() < d) d = c.z();
    ++landed;
  }
  return landed;
}

namespace {
// out[i] = the minimum of r0[2i], r0[2i + 1], r1[2i], r1[2i + 1] for i < n (no NaN: level 0
// stores them as 0). Branch-free, so it vectorises.
OMNIDWA_SIMD_CLONES void min_of_pairs(const double* r0, const double* r1, int n, double* out) {
  for (int i = 0; i < n; ++i) {
    const double a = r0[2 * i] < r0[2 * i + 1] ? r0[2 * i] : r0[2 * i + 1];
    const double b = r1[2 * i] < r1[2 * i + 1] ? r1[2 * i] : r1[2 * i + 1];
    out[i] = a < b ? a : b;
  }
}
// Level 0: the image with no information (0, negative, NaN) stored as 0.
OMNIDWA_SIMD_CLONES void sanitise(const double* d, std::size_t n, double* out) {
  for (std::size_t i = 0; i < n; ++i) out[i] = d[i] > 0.0 ? d[i] : 0.0;
}
}  // namespace

void DepthMinPyramid::build(const DepthFrame& frame) {
  levels_.clear();
  int w = frame.camera.width_px, h = frame.camera.height_px;
  if (w < 1 || h < 1 || frame.depth_m.size() != frame.camera.pixel_count()) {
    data_.clear();
    return;
  }
  std::size_t total = 0;
  for (;;) {
    levels_.push_back({w, h, total});
    total += static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    if (w == 1 && h == 1) break;
    w = (w + 1) / 2;
    h = (h + 1) / 2;
  }
  data_.resize(total);
  sanitise(frame.depth_m.data(), frame.depth_m.size(), data_.data());  // NaN, negative, 0: no information
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    const Level& lo = levels_[l - 1];
    const Level& hi = levels_[l];
    const int full_w = lo.w / 2;  // cells of this level with a right neighbour below them
    for (int j = 0; j < hi.h; ++j) {
      const double* r0 = data_.data() + lo.offset + static_cast<std::size_t>(2 * j) * lo.w;
      // The last row of an odd-height level has no row below: it is its own pair.
      const double* r1 = 2 * j + 1 < lo.h ? r0 + lo.w : r0;
      double* out = data_.data() + hi.offset + static_cast<std::size_t>(j) * hi.w;
      min_of_pairs(r0, r1, full_w, out);
      if (full_w < hi.w) out[full_w] = std::min(r0[2 * full_w], r1[2 * full_w]);  // odd width
    }
  }
}

bool DepthMinPyramid::all_deeper_than(int u0, int v0, int u1, int v1, double depth_m) const {
  if (levels_.empty()) return false;
  std::size_t l = 0;
  while (l + 1 < levels_.size() &&
         ((u1 >> l) - (u0 >> l) >= kMaxCellsPerAxis || (v1 >> l) - (v0 >> l) >= kMaxCellsPerAxis))
    ++l;
  const Level& L = levels_[l];
  const int i0 = u0 >> l, i1 = u1 >> l, j0 = v0 >> l, j1 = v1 >> l;
  for (int j = j0; j <= j1; ++j) {
    const double* row = data_.data() + L.offset + static_cast<std::size_t>(j) * L.w;
    for (int i = i0; i <= i1; ++i)
      if (!(row[i] > depth_m)) return false;
  }
  return true;
}

}  // namespace omnidwa
