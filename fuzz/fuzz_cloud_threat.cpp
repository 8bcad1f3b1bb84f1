// Fuzz target: the library's sensor inputs, as a caller (a ROS node, a driver) could hand them
// over: an obstacle cloud (KdTreeMap, checked against the brute-force oracle), a depth cloud into
// the unknown-obstacle memory (both memories), depth images from clouds, threat messages into
// ThreatMemory and the CPA test. Every double comes raw from the input (NaN, inf, 1e308 reach
// every entry point). A finding: a crash, a sanitizer report, an exception other than the
// documented std::invalid_argument of a constructor, or a KD-tree answer that differs from
// the oracle's.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "omnidwa/depth_frame.hpp"
#include "omnidwa/evasion.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/threat_memory.hpp"
#include "omnidwa/unknown_obstacles.hpp"

namespace {

double raw_double(FuzzedDataProvider& in) {
  const auto bits = in.ConsumeIntegral<std::uint64_t>();
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
// Half the values raw (any bit pattern), half small and finite (so geometry is exercised too).
double value(FuzzedDataProvider& in) {
  return in.ConsumeBool() ? raw_double(in) : in.ConsumeFloatingPointInRange(-8.0, 8.0);
}
omnidwa::Vec3 vec(FuzzedDataProvider& in) { return {value(in), value(in), value(in)}; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omnidwa;
  FuzzedDataProvider in(data, size);

  // 1. Static cloud -> KD-tree, queries compared with the oracle.
  std::vector<Vec3> cloud(in.ConsumeIntegralInRange<std::size_t>(0, 64));
  for (auto& p : cloud) p = vec(in);
  std::unique_ptr<KdTreeMap> kd;
  try {
    kd = std::make_unique<KdTreeMap>(cloud);
  } catch (const std::invalid_argument&) {
    // Documented: a non-finite point is refused.
  }
  const BruteForceMap oracle(cloud);
  if (kd) {
    for (int q = 0; q < 4; ++q) {
      const Vec3 p = vec(in);
      const double r = value(in);
      // A radius must be finite and > 0 (the backends answer false otherwise; the oracle has
      // no such guard).
      if (!p.allFinite() || !std::isfinite(r) || !(r > 0.0)) continue;
      if (kd->any_closer_than(p, r) != oracle.any_closer_than(p, r)) __builtin_trap();
      if (kd->nearest_squared(p) != oracle.nearest_squared(p)) __builtin_trap();
    }
  }

  // 2. Depth cloud -> unknown obstacles (Ttl and Raycast memories).
  std::vector<Vec3> depth_cloud(in.ConsumeIntegralInRange<std::size_t>(0, 64));
  for (auto& p : depth_cloud) p = vec(in);
  DepthFrame frame;
  frame.camera = {in.ConsumeIntegralInRange(0, 12), in.ConsumeIntegralInRange(0, 12), value(in), value(in),
                  value(in), value(in), value(in), value(in)};
  frame.T_W_C.p_W = vec(in);
  frame.T_W_C.q_W_B = Quat(value(in), value(in), value(in), value(in));
  frame.points_W = depth_cloud;
  if (frame.camera.width_px > 0 && frame.camera.height_px > 0) (void)depth_image_from_points(depth_cloud, frame);
  for (const auto memory : {ObstacleMemory::Ttl, ObstacleMemory::Raycast}) {
    UnknownObstacleParams up;
    up.memory = memory;
    up.voxel_size_m = in.ConsumeFloatingPointInRange(0.01, 1.0);
    up.max_voxels = in.ConsumeIntegralInRange<std::size_t>(1, 128);
    UnknownObstacleMap unknown(up);
    const double stamp = value(in);
    (void)unknown.integrate(depth_cloud, vec(in), stamp, kd.get());
    (void)unknown.integrate(frame, value(in), kd.get());
    (void)unknown.expire(value(in));
    (void)unknown.forget_outside(vec(in));
    for (const auto& p : unknown.points())
      if (!p.allFinite()) __builtin_trap();
  }

  // 3. Threat messages -> memory, CPA.
  ThreatMemory memory;
  std::vector<ThreatMessage> threats(in.ConsumeIntegralInRange<std::size_t>(0, 8)), out;
  for (auto& t : threats) {
    t.p_W = vec(in);
    t.v_W = vec(in);
    t.stamp_s = value(in);
    t.radius_m = value(in);
    t.id = in.ConsumeIntegralInRange(-2, 4);
  }
  const Vec3 p_vehicle = vec(in), v_vehicle = vec(in);
  const double now = value(in);
  memory.update(now, threats, p_vehicle, out);
  (void)memory.observe(frame, value(in));
  std::vector<Vec3> volume;
  const double horizon = in.ConsumeFloatingPointInRange(0.0, 3.0);
  memory.volume_points(now, horizon, volume);
  const EvasionParams ep;
  for (const auto& t : out) {
    const auto cpa = compute_cpa(t, p_vehicle, v_vehicle, now, ep, 0.5);
    if (cpa.valid && !std::isfinite(cpa.d_miss_m)) __builtin_trap();
  }
  return 0;
}
