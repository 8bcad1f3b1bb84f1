#include "omnidwa/sim/depth_camera.hpp"
#include "omnidwa/sim/scenario_settings.hpp"
#include "omnidwa/validation.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "omnidwa/vehicle.hpp"  // throw_if_invalid

// Scene layout (two-level instancing, RTC_MAX_INSTANCE_LEVEL_COUNT = 1 suffices):
//   top scene (DYNAMIC, LOW build quality): instance 0 = the static scene (identity), then one
//   instance per moving object (its own child scene: a sphere point at the origin or a box mesh
//   centred at the origin in its frame O).
// Moving objects move by rtcSetGeometryTransform on their instance + rtcCommitScene(top): only
// the top-level BVH over a handful of instances is rebuilt; the static BVH is built once.
// Embree works in float; every hit is refined in double against the same primitive (plane of
// the hit triangle, or the sphere), so depths are exact to double rounding, not float.

namespace omnidwa::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();


// Double-precision re-intersection with the plane of triangle (a, b, c); keeps the Embree value
// when the plane is parallel or the refined value disagrees (should not happen).
double refine_triangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c,
                       double t_float) {
  const Vec3 n = (b - a).cross(c - a);
  const double den = n.dot(d);
  if (!(std::abs(den) > 0.0)) return t_float;
  const double t = n.dot(a - o) / den;
  if (!std::isfinite(t) || std::abs(t - t_float) > 1e-3 * (1.0 + t_float)) return t_float;
  return t;
}

double refine_sphere(const Vec3& o, const Vec3& d, const Vec3& c, double r, double t_float) {
  const Vec3 oc = o - c;
  const double a = d.squaredNorm();
  const double b = oc.dot(d);
  const double disc = b * b - a * (oc.squaredNorm() - r * r);
  if (!(disc >= 0.0) || !(a > 0.0)) return t_float;
  const double s = std::sqrt(disc);
  const double t0 = (-b - s) / a, t1 = (-b + s) / a;
  const double t = std::abs(t0 - t_float) <= std::abs(t1 - t_float) ? t0 : t1;
  if (std::abs(t - t_float) > 1e-3 * (1.0 + t_float)) return t_float;
  return t;
}

void error_callback(void* user, RTCError code, const char* str) {
  auto* msg = static_cast<std::string*>(user);
  if (msg->empty()) msg->assign("Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                                (str ? str : ""));
}

void set_transform(RTCGeometry inst, const Vec3& p_W, const Quat& q_W_O) {
  const Mat3 R = q_W_O.toRotationMatrix();
  float xfm[12];  // column major 3x4
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) xfm[3 * c + r] = static_cast<float>(R(r, c));
  for (int r = 0; r < 3; ++r) xfm[9 + r] = static_cast<float>(p_W[r]);
  rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
  rtcCommitGeometry(inst);
}

}  // namespace

double DepthCameraParams::focal_px() const {
  return 0.5 * width_px / std::tan(0.5 * horizontal_fov_deg * kPi / 180.0);
}

double DepthCameraParams::vertical_fov_deg() const {
  return 2.0 * std::atan(0.5 * height_px / focal_px()) * 180.0 / kPi;
}

std::vector<std::string> DepthCameraParams::validate() const {
  // The ranges from the description (scenario_settings.hpp); the one cross-field check by hand.
  std::vector<std::string> p = config::range_problems(*this, "");
  if (std::isfinite(max_range_m) && !(max_range_m > min_range_m))  // non-finite: the range check above
    p.push_back("max_range_m must be finite and > min_range_m (" + format_number(min_range_m) + "), got " +
                format_number(max_range_m));
  return p;
}

struct DepthCamera::Impl {
  enum class InstKind { Static, Sphere, Box };
  struct Instance {
    InstKind kind;
    std::size_t index;   // into world's moving_spheres() / moving_boxes()
    RTCGeometry geom;    // retained
  };

  DepthCameraParams params;
  const World* world;
  std::string error;
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  std::vector<RTCScene> children;         // retained child scenes
  std::vector<Instance> instances;        // by top-level geomID
  std::vector<TriangleMesh> static_geoms; // by geomID in the static scene (world frame)
  std::vector<TriangleMesh> box_meshes_O; // by moving box index (box frame)
  std::uint64_t built_revision = 0;
  double synced_time_s = std::numeric_limits<double>::quiet_NaN();
  bool built = false;

  std::vector<Vec3> dirs_C;    // per sample, scan order
  std::vector<double> depth;   // per sample, true depth or +inf

  Impl(DepthCameraParams p, const World& w) : params(std::move(p)), world(&w) {
    throw_if_invalid(params.validate(), "DepthCameraParams");
    device = rtcNewDevice(nullptr);
    if (!device)
      throw std::runtime_error("DepthCamera: rtcNewDevice failed (error " +
                               std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
    rtcSetDeviceErrorFunction(device, error_callback, &error);
    const int cols = params.sampled_cols(), rows = params.sampled_rows();
    dirs_C.resize(static_cast<std::size_t>(cols) * rows);
    depth.resize(dirs_C.size());
    const double f = params.focal_px();
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        dirs_C[static_cast<std::size_t>(r) * cols + c] =
            Vec3((c * params.pixel_stride - params.cx_px()) / f,
                 (r * params.pixel_stride - params.cy_px()) / f, 1.0);
    try {
      build();
    } catch (...) {
      release();
      rtcReleaseDevice(device);
      throw;
    }
  }

  ~Impl() {
    release();
    if (device) rtcReleaseDevice(device);
  }

  void release() {
    for (auto& i : instances) rtcReleaseGeometry(i.geom);
    for (auto s : children) rtcReleaseScene(s);
    if (top) rtcReleaseScene(top);
    instances.clear();
    children.clear();
    static_geoms.clear();
    box_meshes_O.clear();
    top = nullptr;
    built = false;
  }

  void check_error(const char* where) {
    if (!error.empty()) {
      std::string e = "DepthCamera (" + std::string(where) + "): " + error;
      error.clear();
      throw std::runtime_error(e);
    }
  }

  RTCGeometry make_triangle_geometry(const TriangleMesh& m) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.vertices_W.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.triangles.size()));
    check_error("geometry buffers");
    for (std::size_t i = 0; i < m.vertices_W.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(m.vertices_W[i][k]);
    for (std::size_t i = 0; i < m.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = m.triangles[i][k];
    rtcCommitGeometry(g);
    return g;
  }

  RTCScene new_child_scene() {
    RTCScene s = rtcNewScene(device);
    rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
    children.push_back(s);
    return s;
  }

  void add_instance(RTCScene child, InstKind kind, std::size_t index, const Vec3& p_W,
                    const Quat& q_W_O) {
    RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, child);
    rtcSetGeometryTimeStepCount(inst, 1);
    set_transform(inst, p_W, q_W_O);
    const auto id = static_cast<unsigned>(instances.size());
    rtcAttachGeometryByID(top, inst, id);
    instances.push_back({kind, index, inst});
  }

  void build() {
    release();
    const World& w = *world;
    top = rtcNewScene(device);
    rtcSetSceneFlags(top, RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(top, RTC_BUILD_QUALITY_LOW);

    // Static part: every static mesh and every box, one triangle geometry each.
    for (const auto& s : w.static_meshes()) static_geoms.push_back(s.mesh_W);
    for (const auto& b : w.boxes()) static_geoms.push_back(make_box(b.center_W, b.size_m, b.q_W_O));
    bool any_static = false;
    for (const auto& m : static_geoms) any_static = any_static || !m.triangles.empty();
    if (any_static) {
      RTCScene st = new_child_scene();
      for (std::size_t g = 0; g < static_geoms.size(); ++g) {
        if (static_geoms[g].triangles.empty()) continue;
        RTCGeometry geom = make_triangle_geometry(static_geoms[g]);
        rtcAttachGeometryByID(st, geom, static_cast<unsigned>(g));
        rtcReleaseGeometry(geom);
      }
      rtcCommitScene(st);
      add_instance(st, InstKind::Static, 0, Vec3::Zero(), Quat::Identity());
    }

    if (!w.moving_spheres().empty() &&
        !rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_POINT_GEOMETRY_SUPPORTED))
      throw std::runtime_error("DepthCamera: this Embree build lacks point (sphere) geometry");
    for (std::size_t i = 0; i < w.moving_spheres().size(); ++i) {
      const auto& s = w.moving_spheres()[i];
      RTCScene child = new_child_scene();
      RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                            RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
      check_error("sphere buffer");
      v[0] = v[1] = v[2] = 0.0f;
      v[3] = static_cast<float>(s.radius_m);
      rtcCommitGeometry(g);
      rtcAttachGeometryByID(child, g, 0);
      rtcReleaseGeometry(g);
      rtcCommitScene(child);
      add_instance(child, InstKind::Sphere, i, s.p_W, Quat::Identity());
    }
    for (std::size_t i = 0; i < w.moving_boxes().size(); ++i) {
      const auto& b = w.moving_boxes()[i];
      box_meshes_O.push_back(make_box(Vec3::Zero(), b.size_m));
      RTCScene child = new_child_scene();
      RTCGeometry g = make_triangle_geometry(box_meshes_O.back());
      rtcAttachGeometryByID(child, g, 0);
      rtcReleaseGeometry(g);
      rtcCommitScene(child);
      add_instance(child, InstKind::Box, i, b.p_W, b.q_W_O);
    }
    rtcCommitScene(top);
    check_error("scene build");
    built_revision = w.structure_revision();
    synced_time_s = w.time_s();
    built = true;
  }

  void sync() {
    const World& w = *world;
    if (!built || w.structure_revision() != built_revision) {
      build();
      return;
    }
    if (w.time_s() == synced_time_s) return;
    bool moved = false;
    for (auto& inst : instances) {
      if (inst.kind == InstKind::Sphere) {
        set_transform(inst.geom, w.moving_spheres()[inst.index].p_W, Quat::Identity());
        moved = true;
      } else if (inst.kind == InstKind::Box) {
        const auto& b = w.moving_boxes()[inst.index];
        set_transform(inst.geom, b.p_W, b.q_W_O);
        moved = true;
      }
    }
    if (moved) rtcCommitScene(top);
    synced_time_s = w.time_s();
  }

  // Refined depth of a hit (ray o + t d in W, d = R_W_C d_C so t is the depth).
  double refine(const Vec3& o, const Vec3& d, unsigned inst_id, unsigned geom_id, unsigned prim_id,
                double t_float) const {
    if (inst_id >= instances.size()) return t_float;
    const Instance& inst = instances[inst_id];
    const World& w = *world;
    switch (inst.kind) {
      case InstKind::Static: {
        if (geom_id >= static_geoms.size()) return t_float;
        const TriangleMesh& m = static_geoms[geom_id];
        if (prim_id >= m.triangles.size()) return t_float;
        const auto& tri = m.triangles[prim_id];
        return refine_triangle(o, d, m.vertices_W[tri[0]], m.vertices_W[tri[1]],
                               m.vertices_W[tri[2]], t_float);
      }
      case InstKind::Sphere: {
        const auto& s = w.moving_spheres()[inst.index];
        return refine_sphere(o, d, s.p_W, s.radius_m, t_float);
      }
      case InstKind::Box: {
        const auto& b = w.moving_boxes()[inst.index];
        const TriangleMesh& m = box_meshes_O[inst.index];
        if (prim_id >= m.triangles.size()) return t_float;
        const Quat q_O_W = b.q_W_O.conjugate();
        const Vec3 o_O = q_O_W * (o - b.p_W), d_O = q_O_W * d;
        const auto& tri = m.triangles[prim_id];
        return refine_triangle(o_O, d_O, m.vertices_W[tri[0]], m.vertices_W[tri[1]],
                               m.vertices_W[tri[2]], t_float);
      }
    }
    return t_float;
  }

  // Fills depth[] with the true depth of every sample (+inf for no hit within max range).
  void cast(const Pose& T_W_C) {
    sync();
    const int cols = params.sampled_cols(), rows = params.sampled_rows();
    const Mat3 R = T_W_C.q_W_B.normalized().toRotationMatrix();
    const Vec3& o = T_W_C.p_W;
    const float tfar = static_cast<float>(params.max_range_m * (1.0 + 1e-6));
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    std::size_t sample[16];
    for (int r0 = 0; r0 < rows; r0 += 4)
      for (int c0 = 0; c0 < cols; c0 += 4) {
        for (int k = 0; k < 16; ++k) {
          const int r = r0 + k / 4, c = c0 + k % 4;
          const bool ok = r < rows && c < cols;
          valid[k] = ok ? -1 : 0;
          const std::size_t s = ok ? static_cast<std::size_t>(r) * cols + c : 0;
          sample[k] = s;
          const Vec3 d = R * dirs_C[s];
          rh.ray.org_x[k] = static_cast<float>(o.x());
          rh.ray.org_y[k] = static_cast<float>(o.y());
          rh.ray.org_z[k] = static_cast<float>(o.z());
          rh.ray.dir_x[k] = static_cast<float>(d.x());
          rh.ray.dir_y[k] = static_cast<float>(d.y());
          rh.ray.dir_z[k] = static_cast<float>(d.z());
          rh.ray.tnear[k] = 0.0f;
          rh.ray.tfar[k] = tfar;
          rh.ray.time[k] = 0.0f;
          rh.ray.mask[k] = 0xFFFFFFFFu;
          rh.ray.id[k] = static_cast<unsigned>(k);
          rh.ray.flags[k] = 0;
          rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, top, &ctx, &rh);
        for (int k = 0; k < 16; ++k) {
          if (!valid[k]) continue;
          double z = kInf;
          if (rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID) {
            const Vec3 d = R * dirs_C[sample[k]];
            z = refine(o, d, rh.hit.instID[0][k], rh.hit.geomID[k], rh.hit.primID[k],
                       static_cast<double>(rh.ray.tfar[k]));
            if (!(z >= 0.0) || z > params.max_range_m) z = kInf;
          }
          depth[sample[k]] = z;
        }
      }
  }

  // Calls out(sample, z_meas, d_W) for every sample in scan order, z_meas = 0 for no return.
  template <class Out>
  void measure(const Pose& T_W_C, Rng& rng, Out&& out) {
    cast(T_W_C);
    const Mat3 R = T_W_C.q_W_B.normalized().toRotationMatrix();
    std::normal_distribution<double> normal(0.0, 1.0);
    for (std::size_t s = 0; s < depth.size(); ++s) {
      double z = depth[s];
      if (z == kInf) {
        out(s, 0.0, R);
        continue;
      }
      const double sigma = params.noise_stddev_m + params.noise_per_m2 * z * z;
      if (sigma > 0.0) z += sigma * normal(rng);
      if (!(z >= params.min_range_m && z <= params.max_range_m)) z = 0.0;
      out(s, z, R);
    }
  }
};

DepthCamera::DepthCamera(DepthCameraParams params, const World& world)
    : impl_(std::make_unique<Impl>(std::move(params), world)) {}
DepthCamera::~DepthCamera() = default;
DepthCamera::DepthCamera(DepthCamera&&) noexcept = default;
DepthCamera& DepthCamera::operator=(DepthCamera&&) noexcept = default;

const DepthCameraParams& DepthCamera::params() const { return impl_->params; }

Vec3 DepthCamera::ray_direction_C(int u_px, int v_px) const {
  const auto& p = impl_->params;
  const double f = p.focal_px();
  return {(u_px - p.cx_px()) / f, (v_px - p.cy_px()) / f, 1.0};
}

std::size_t DepthCamera::rays_per_frame() const { return impl_->dirs_C.size(); }

void DepthCamera::sync_with_world() { impl_->sync(); }

void DepthCamera::capture(const Pose& T_W_C, Rng& rng, std::vector<Vec3>& points_W) {
  points_W.clear();
  const Vec3 o = T_W_C.p_W;
  const auto& dirs = impl_->dirs_C;
  impl_->measure(T_W_C, rng, [&](std::size_t s, double z, const Mat3& R) {
    if (z > 0.0) points_W.push_back(o + z * (R * dirs[s]));
  });
}

void DepthCamera::capture_depth_image(const Pose& T_W_C, Rng& rng, DepthImage& image) {
  const auto& p = impl_->params;
  image.cols = p.sampled_cols();
  image.rows = p.sampled_rows();
  image.stride = p.pixel_stride;
  image.depth_m.resize(impl_->dirs_C.size());
  impl_->measure(T_W_C, rng, [&](std::size_t s, double z, const Mat3&) { image.depth_m[s] = z; });
  // measure() leaves the true depths in impl_->depth: +inf where the ray hit nothing within range.
  image.no_hit.resize(impl_->depth.size());
  for (std::size_t s = 0; s < impl_->depth.size(); ++s) image.no_hit[s] = impl_->depth[s] == kInf ? 1 : 0;
}

}  // namespace omnidwa::sim
