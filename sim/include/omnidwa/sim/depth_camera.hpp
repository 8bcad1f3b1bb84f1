#pragma once
// A pinhole depth camera ray-cast against the World with Embree 3 (kept private: pimpl).
//
// Camera frame C: x right, y down, z the optical axis (vehicle.hpp CameraMount). Pixel (u, v)
// (u the column, v the row, integer pixel centres) looks along
//   d_C = ((u - cx) / f, (v - cy) / f, 1),   f = (width/2) / tan(hfov/2), cx = width/2,
//   cy = height/2,
// so pixel (width/2, height/2) lies on the optical axis. A hit at ray parameter t has depth
// z = t (measured along the optical axis, as a real depth camera reports it).
// Measurement: z_meas = z + N(0, sigma(z)^2), sigma(z) = noise_stddev_m + noise_per_m2 z^2;
// a pixel returns a point iff its ray hits something with true depth <= max_range_m and
// min_range_m <= z_meas <= max_range_m; the point is c_W + z_meas * R_W_C d_C (on the pixel's
// ray). Surfaces nearer than min_range_m still occlude (they just give no point).
// Moving objects are Embree instances of their own small scenes; when the world time has
// changed, capture() moves them with rtcSetGeometryTransform and recommits only the top-level
// scene (the static BVH is built once). Hits are refined in double precision.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "omnidwa/depth_frame.hpp"
#include "omnidwa/geometry.hpp"
#include "omnidwa/sampler.hpp"  // Rng
#include "omnidwa/sim/world.hpp"

namespace omnidwa::sim {

struct DepthCameraParams {
  int width_px = 160;
  int height_px = 120;
  double horizontal_fov_deg = 87.0;  //!< like a RealSense D435
  double min_range_m = 0.2;          //!< on depth (along the optical axis)
  double max_range_m = 6.0;          //!< on depth (along the optical axis)
  double rate_hz = 15.0;             //!< frame rate; the simulator decides when to capture
  double noise_stddev_m = 0.0;       //!< constant part of the depth noise std dev [m]
  double noise_per_m2 = 0.0;         //!< depth^2 part: sigma += noise_per_m2 * z^2 [1/m]
  int pixel_stride = 1;              //!< cast every stride-th column and row (from 0)

  double focal_px() const;  //!< f [px], same for both axes (square pixels)
  double cx_px() const { return 0.5 * width_px; }
  double cy_px() const { return 0.5 * height_px; }
  double vertical_fov_deg() const;
  double period_s() const { return 1.0 / rate_hz; }
  int sampled_cols() const { return (width_px + pixel_stride - 1) / pixel_stride; }
  int sampled_rows() const { return (height_px + pixel_stride - 1) / pixel_stride; }

  //! Every problem, each naming the field and its value; empty when usable.
  std::vector<std::string> validate() const;
};

//! Depth per cast pixel, row-major over the sampled grid (sampled_rows x sampled_cols);
//! element (r, c) is pixel (u = c * stride, v = r * stride). 0 means no return.
struct DepthImage {
  int cols = 0;
  int rows = 0;
  int stride = 1;
  std::vector<double> depth_m;
  //! Per sample (same layout; filled by capture_depth_image): 1 where the ray hit nothing
  //! within max_range_m (depth_m is 0 there), 0 where depth_m is a return or the hit gave no
  //! measurement (nearer than min_range_m, or the noisy depth left [min_range_m, max_range_m]).
  std::vector<std::uint8_t> no_hit;
  double at(int col, int row) const { return depth_m[static_cast<std::size_t>(row) * cols + col]; }
};

class DepthCamera {
 public:
  //! Builds the Embree scene from every object of `world` (which must outlive the camera).
  //! Throws std::invalid_argument for bad params, std::runtime_error for an Embree failure.
  DepthCamera(DepthCameraParams params, const World& world);
  ~DepthCamera();
  DepthCamera(DepthCamera&&) noexcept;
  DepthCamera& operator=(DepthCamera&&) noexcept;
  DepthCamera(const DepthCamera&) = delete;
  DepthCamera& operator=(const DepthCamera&) = delete;

  const DepthCameraParams& params() const;
  //! Unnormalised ray direction of pixel (u, v) in C, with z = 1.
  Vec3 ray_direction_C(int u_px, int v_px) const;
  //! Number of rays per frame (sampled_cols * sampled_rows).
  std::size_t rays_per_frame() const;

  //! Ray casts one frame from T_W_C (= T_W_B * T_B_C) against the world at its current time
  //! and replaces points_W with the world-frame points of the returns (scan order: rows, then
  //! columns). Draws normal variates from rng only when sigma > 0. Our code allocates only if
  //! points_W lacks capacity (reserve rays_per_frame()); Embree's top-level commit after the
  //! world time changed allocates internally. Not thread-safe (one camera per thread); runs
  //! on the calling thread (16-ray packets over 4 x 4 pixel tiles).
  void capture(const Pose& T_W_C, Rng& rng, std::vector<Vec3>& points_W);
  //! The same measurement as capture() (same rng use) as a depth image.
  //! Also fills image.no_hit (which pixels hit nothing within max_range_m).
  void capture_depth_image(const Pose& T_W_C, Rng& rng, DepthImage& image);

  //! Brings the scene up to date with the world: moving-object instance transforms when the
  //! time changed, a full rebuild when objects were added. capture() calls it.
  void sync_with_world();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! The core's view of a captured frame (sim/src/depth_frame_bridge.cpp): the camera model of
//! the sampled grid (width = cols, height = rows, fx = fy = focal_px / stride,
//! cx = cx_px / stride, cy = cy_px / stride, so pixel (c, r) has the ray of pixel
//! (c * stride, r * stride) of the full image; min/max range from params), T_W_C, the depth
//! image with depth 0 mapped to DepthFrame::kNoReturn where image.no_hit says the ray hit
//! nothing within max_range_m and to kNoInfo everywhere else (an image without no_hit: all
//! kNoInfo), and points_W = the returns, computed as capture() computes them (same values,
//! same scan order). Reuses frame's buffers. Throws std::invalid_argument when the image's
//! size or stride does not match params (or no_hit is neither empty nor of the image's size).
void to_depth_frame(const DepthCameraParams& params, const DepthImage& image, const Pose& T_W_C,
                    DepthFrame& frame);

}  // namespace omnidwa::sim
