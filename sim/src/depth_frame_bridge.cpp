// DepthCamera's DepthImage -> the core's DepthFrame (depth_camera.hpp, to_depth_frame).
#include <stdexcept>
#include <string>

#include "omnidwa/sim/depth_camera.hpp"

namespace omnidwa::sim {

void to_depth_frame(const DepthCameraParams& params, const DepthImage& image, const Pose& T_W_C,
                    DepthFrame& frame) {
  const std::size_t n = static_cast<std::size_t>(image.cols) * static_cast<std::size_t>(image.rows);
  if (image.cols != params.sampled_cols() || image.rows != params.sampled_rows() ||
      image.stride != params.pixel_stride || image.depth_m.size() != n ||
      !(image.no_hit.empty() || image.no_hit.size() == n))
    throw std::invalid_argument("to_depth_frame: the image (" + std::to_string(image.cols) + " x " +
                                std::to_string(image.rows) + ", stride " + std::to_string(image.stride) +
                                ", " + std::to_string(image.depth_m.size()) + " depths, " +
                                std::to_string(image.no_hit.size()) + " no_hit flags) does not match the camera (" +
                                std::to_string(params.sampled_cols()) + " x " + std::to_string(params.sampled_rows()) +
                                ", stride " + std::to_string(params.pixel_stride) + ")");
  const double f = params.focal_px();
  const double stride = params.pixel_stride;
  PinholeCamera& cam = frame.camera;
  cam.width_px = image.cols;
  cam.height_px = image.rows;
  cam.fx_px = cam.fy_px = f / stride;
  cam.cx_px = params.cx_px() / stride;
  cam.cy_px = params.cy_px() / stride;
  cam.min_range_m = params.min_range_m;
  cam.max_range_m = params.max_range_m;
  frame.T_W_C = T_W_C;
  frame.depth_m.resize(n);
  frame.points_W.clear();
  // The same arithmetic as DepthCamera::capture(): o + z * (R * d_C), d_C of the full-image pixel.
  const Mat3 R = T_W_C.q_W_B.normalized().toRotationMatrix();
  const Vec3 o = T_W_C.p_W;
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const std::size_t s = static_cast<std::size_t>(r) * image.cols + c;
      const double z = image.depth_m[s];
      if (z > 0.0) {
        frame.depth_m[s] = z;
        const Vec3 d_C((c * params.pixel_stride - params.cx_px()) / f, (r * params.pixel_stride - params.cy_px()) / f,
                       1.0);
        frame.points_W.push_back(o + z * (R * d_C));
      } else {
        frame.depth_m[s] = !image.no_hit.empty() && image.no_hit[s] ? DepthFrame::kNoReturn : DepthFrame::kNoInfo;
      }
    }
}

}  // namespace omnidwa::sim
