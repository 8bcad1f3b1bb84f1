#pragma once
// One depth-camera frame as the core sees it: a pinhole camera model, the camera pose, a depth
// image and the frame's points. The obstacle memory (unknown_obstacles.hpp, memory Raycast)
// uses the image to clear voxels a camera ray was seen to pass through.
//
// Camera frame C: x right, y down, z the optical axis (vehicle.hpp CameraMount). Pixel (u, v)
// (u the column, v the row; integer pixel centres) looks along
//   d_C = ((u - cx) / fx, (v - cy) / fy, 1)
// and covers the image area [u - 1/2, u + 1/2) x [v - 1/2, v + 1/2). A point p_C with z > 0
// projects to (fx x / z + cx, fy y / z + cy), i.e. into pixel (floor(. + 1/2), floor(. + 1/2)).
//
// Depth image values, row-major (v * width + u), depth along the optical axis:
//   d > 0 finite   a return: the pixel's ray hit a surface at depth d (it may be < min_range_m
//                  for a cloud turned into an image; it still occludes);
//   kNoReturn      +inf: the sensor reports that the ray hit nothing within max_range_m (free
//                  up to max_range_m);
//   kNoInfo        0 (also any negative or NaN value): nothing is known along the ray (dropout,
//                  out of the measurable range, a hole between the points of a cloud).
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"

namespace omnidwa {

struct PinholeCamera {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  double min_range_m = 0.0;  //!< on depth (along the optical axis)
  double max_range_m = 0.0;  //!< on depth (along the optical axis)

  //! Unnormalised ray direction of pixel (u, v) in C, with z = 1.
  Vec3 ray_direction_C(int u_px, int v_px) const {
    return {(u_px - cx_px) / fx_px, (v_px - cy_px) / fy_px, 1.0};
  }
  //! Continuous image coordinates of p_C; only meaningful for p_C.z() > 0.
  double u_of(const Vec3& p_C) const { return fx_px * p_C.x() / p_C.z() + cx_px; }
  double v_of(const Vec3& p_C) const { return fy_px * p_C.y() / p_C.z() + cy_px; }
  std::size_t pixel_count() const {
    return static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px);
  }
  //! Every problem, each naming the field and its value; empty when usable.
  std::vector<std::string> validate() const;
  //! validate().empty() without building strings (no allocation).
  bool valid() const;
};

struct DepthFrame {
  static constexpr double kNoInfo = 0.0;
  static constexpr double kNoReturn = std::numeric_limits<double>::infinity();

  PinholeCamera camera;
  Pose T_W_C;                  //!< camera pose: p_W = T_W_C.transform(p_C)
  std::vector<double> depth_m; //!< camera.pixel_count() values, row-major, see the file comment
  std::vector<Vec3> points_W;  //!< the frame's returns in W (what UnknownObstacleMap inserts)

  double at(int u_px, int v_px) const {
    return depth_m[static_cast<std::size_t>(v_px) * static_cast<std::size_t>(camera.width_px) +
                   static_cast<std::size_t>(u_px)];
  }
  //! Every problem (camera, image size, pose), each naming the field and its value.
  std::vector<std::string> validate() const;
  //! validate().empty() without building strings (no allocation).
  bool valid() const;
};

//! Fills frame.depth_m from an unorganised cloud with a z-buffer: every finite point with
//! depth z > 0 that projects into the image sets its pixel to the smallest such z; every other
//! pixel is kNoInfo. frame.camera and frame.T_W_C must be set; frame.points_W is left as it
//! is. For sensors that only give clouds (a lidar, a camera driver's point cloud): a cloud
//! cannot say "nothing within max range", so such an image never holds kNoReturn, and a
//! voxel is only cleared where a point was seen behind it. Reuses depth_m's capacity.
//! Returns the number of points that landed in the image.
std::size_t depth_image_from_points(const std::vector<Vec3>& points_W, DepthFrame& frame);

//! A min-pyramid over a depth image: level 0 is the image (kNoInfo, negative and NaN stored
//! as 0), each next level the minimum of 2 x 2 cells of the one below (ceil sizes). Answers
//! "is every pixel of a rectangle deeper than d" in O(1): it reads at most 8 x 8 cells of the
//! finest level at which the rectangle spans that few, so for a large rectangle it may also
//! read pixels just outside it (a superset: the answer errs only towards "no"). Building is
//! O(pixels); the buffers are reused (no allocation once they have grown).
class DepthMinPyramid {
 public:
  void build(const DepthFrame& frame);
  //! True iff every pixel of the inclusive rectangle [u0, u1] x [v0, v1] (which must lie in
  //! the image, u0 <= u1, v0 <= v1) - and of the superset read - has depth > depth_m.
  bool all_deeper_than(int u0, int v0, int u1, int v1, double depth_m) const;
  int levels() const { return static_cast<int>(levels_.size()); }

 private:
  struct Level {
    int w = 0, h = 0;
    std::size_t offset = 0;
  };
  std::vector<Level> levels_;
  std::vector<double> data_;
};

}  // namespace omnidwa
