#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "omnidwa/depth_frame.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

bool contains_text(const std::vector<std::string>& v, const std::string& s) {
  return std::any_of(v.begin(), v.end(), [&](const std::string& e) { return e.find(s) != std::string::npos; });
}

// Looking along world +x: camera x = world -y, camera y = world -z, camera z = world +x.
const Quat kLookAlongX(0.5, -0.5, 0.5, -0.5);

PinholeCamera small_camera() {
  PinholeCamera c;
  c.width_px = 16;
  c.height_px = 12;
  c.fx_px = c.fy_px = 10.0;
  c.cx_px = 8.0;
  c.cy_px = 6.0;
  c.min_range_m = 0.2;
  c.max_range_m = 6.0;
  return c;
}

}  // namespace

TEST(DepthFrame, ValidateNamesFieldAndValue) {
  DepthFrame f;
  f.camera = small_camera();
  f.depth_m.assign(f.camera.pixel_count(), DepthFrame::kNoInfo);
  EXPECT_TRUE(f.valid());
  EXPECT_TRUE(f.validate().empty());
  f.camera.fx_px = 0.0;
  f.camera.max_range_m = 0.1;  // < min 0.2
  f.T_W_C.q_W_B = Quat(2, 0, 0, 0);
  EXPECT_FALSE(f.valid());
  const auto e = f.validate();
  EXPECT_TRUE(contains_text(e, "camera.fx_px must be finite and > 0, got 0"));
  EXPECT_TRUE(contains_text(e, "camera.max_range_m must be finite and > min_range_m (0.2), got 0.1"));
  EXPECT_TRUE(contains_text(e, "T_W_C.q_W_B must be a unit quaternion"));
  DepthFrame g;
  g.camera = small_camera();
  g.depth_m.resize(3);
  EXPECT_FALSE(g.valid());
  EXPECT_TRUE(contains_text(g.validate(), "depth_m must hold width_px * height_px = 192 values, got 3"));
}

TEST(DepthFrame, ProjectionInvertsThePixelRay) {
  const PinholeCamera c = small_camera();
  for (int v = 0; v < c.height_px; ++v)
    for (int u = 0; u < c.width_px; ++u) {
      const Vec3 p = 2.5 * c.ray_direction_C(u, v);
      EXPECT_NEAR(c.u_of(p), u, 1e-12);
      EXPECT_NEAR(c.v_of(p), v, 1e-12);
    }
}

TEST(DepthFrame, CloudToImageKeepsTheNearestPointAndNeverSaysNoReturn) {
  DepthFrame f;
  f.camera = small_camera();
  f.T_W_C = Pose{Vec3(0, 0, 1), kLookAlongX};
  // Pixel (8, 6) is on the optical axis (world +x from (0, 0, 1)).
  // Pixel (10, 6): d_C = (0.2, 0, 1) -> world direction (1, -0.2, 0).
  const std::vector<Vec3> cloud{Vec3(3, 0, 1), Vec3(2, 0, 1), Vec3(4, 0, 1),  // same pixel: 2 wins
                                Vec3(2, -0.4, 1),                             // pixel (10, 6)
                                Vec3(-1, 0, 1),                               // behind the camera
                                Vec3(1, 5, 1),                                // outside the image
                                Vec3(NAN, 0, 0)};
  EXPECT_EQ(depth_image_from_points(cloud, f), 4u);
  ASSERT_EQ(f.depth_m.size(), 192u);
  EXPECT_EQ(f.at(8, 6), 2.0);
  EXPECT_NEAR(f.at(10, 6), 2.0, 1e-12);
  int returns = 0;
  for (double d : f.depth_m) {
    EXPECT_NE(d, DepthFrame::kNoReturn);
    if (d != DepthFrame::kNoInfo) ++returns;
  }
  EXPECT_EQ(returns, 2);
  EXPECT_TRUE(f.points_W.empty()) << "points_W is the caller's";
}

TEST(DepthFrame, MinPyramidIsExactForSmallRectanglesAndConservativeForLarge) {
  DepthFrame f;
  f.camera = small_camera();
  f.camera.width_px = 37;  // odd sizes exercise the ceil halving
  f.camera.height_px = 23;
  f.depth_m.assign(f.camera.pixel_count(), 5.0);
  auto set = [&](int u, int v, double d) { f.depth_m[static_cast<std::size_t>(v) * 37 + u] = d; };
  set(10, 10, 2.0);
  set(36, 22, DepthFrame::kNoInfo);
  set(0, 0, NAN);
  set(20, 5, DepthFrame::kNoReturn);
  DepthMinPyramid p;
  p.build(f);
  EXPECT_EQ(p.levels(), 7);  // 37x23, 19x12, 10x6, 5x3, 3x2, 2x1, 1x1
  EXPECT_TRUE(p.all_deeper_than(11, 10, 18, 17, 4.9));   // 8 x 8 next to the near pixel: exact
  EXPECT_FALSE(p.all_deeper_than(10, 10, 10, 10, 4.9));  // the near pixel itself
  EXPECT_TRUE(p.all_deeper_than(10, 10, 10, 10, 1.9));
  EXPECT_FALSE(p.all_deeper_than(36, 22, 36, 22, 0.0));  // no information never passes
  EXPECT_FALSE(p.all_deeper_than(0, 0, 0, 0, 0.0));      // NaN = no information
  EXPECT_TRUE(p.all_deeper_than(20, 5, 20, 5, 1e300));   // nothing within range passes any depth
  EXPECT_FALSE(p.all_deeper_than(2, 2, 30, 20, 4.9));    // holds the near pixel
  // Brute force: whenever the pyramid says yes, every pixel of the rectangle is deeper.
  for (int u0 = 0; u0 < 37; u0 += 3)
    for (int v0 = 0; v0 < 23; v0 += 2)
      for (int u1 = u0; u1 < 37; u1 += 5)
        for (int v1 = v0; v1 < 23; v1 += 4) {
          double m = INFINITY;
          for (int v = v0; v <= v1; ++v)
            for (int u = u0; u <= u1; ++u) {
              const double d = f.at(u, v);
              m = std::min(m, d > 0.0 ? d : 0.0);
            }
          const bool exact = u1 - u0 < 8 && v1 - v0 < 8;
          for (double t : {1.0, 3.0, 4.99}) {
            const bool got = p.all_deeper_than(u0, v0, u1, v1, t);
            if (got) ASSERT_GT(m, t);
            if (exact) ASSERT_EQ(got, m > t) << u0 << " " << v0 << " " << u1 << " " << v1;
          }
        }
}

// Every level is the exact 2 x 2 minimum of the one below (odd sizes, random depths): the
// answer for any rectangle equals the brute-force minimum over the cells the query reads, the
// rectangle widened to the cell boundaries of the level where it spans at most 8 cells.
TEST(DepthFrame, MinPyramidLevelsAreExactMinimaOfTheirBlocks) {
  for (const auto& [w, h] : {std::pair{37, 23}, std::pair{64, 48}, std::pair{1, 9}, std::pair{33, 1}}) {
    DepthFrame f;
    f.camera = small_camera();
    f.camera.width_px = w;
    f.camera.height_px = h;
    std::mt19937 g(static_cast<unsigned>(w * 100 + h));
    std::uniform_real_distribution<double> d(0.5, 9.0);
    for (int k = 0; k < w * h; ++k) f.depth_m.push_back(k % 17 == 3 ? DepthFrame::kNoInfo : d(g));
    DepthMinPyramid p;
    p.build(f);
    for (int u0 = 0; u0 < w; u0 += 2)
      for (int v0 = 0; v0 < h; v0 += 3)
        for (int u1 = u0; u1 < w; u1 += 3)
          for (int v1 = v0; v1 < h; v1 += 2) {
            int l = 0;
            while (((u1 >> l) - (u0 >> l) >= 8 || (v1 >> l) - (v0 >> l) >= 8)) ++l;
            const int a0 = (u0 >> l) << l, a1 = std::min(w - 1, (((u1 >> l) + 1) << l) - 1);
            const int b0 = (v0 >> l) << l, b1 = std::min(h - 1, (((v1 >> l) + 1) << l) - 1);
            double m = INFINITY;
            for (int v = b0; v <= b1; ++v)
              for (int u = a0; u <= a1; ++u) m = std::min(m, std::max(f.at(u, v), 0.0));
            for (double t : {0.0, m - 1e-9, m, 4.0})
              ASSERT_EQ(p.all_deeper_than(u0, v0, u1, v1, t), m > t) << w << "x" << h << " " << u0 << " " << v0 << " " << u1 << " " << v1;
          }
  }
}
}  // namespace OMNIDWA_UNITY_ID
