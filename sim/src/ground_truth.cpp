#include "omnidwa/sim/ground_truth.hpp"
#include "omnidwa/sim/omnicopter.hpp"
#include "omnidwa/validation.hpp"

#include <fcl/fcl.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "omnidwa/vehicle.hpp"  // throw_if_invalid

namespace omnidwa::sim {
namespace {

using Solver = fcl::detail::GJKSolver_libccd<double>;
using GeomPtr = std::shared_ptr<fcl::CollisionGeometryd>;


fcl::Transform3d to_fcl(const Vec3& p, const Quat& q) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = q.toRotationMatrix();
  tf.translation() = p;
  return tf;
}

// Euclidean distance from point p to the box [lo, hi] (0 inside).
double point_aabb_distance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 e = (lo - p).cwiseMax(p - hi).cwiseMax(Vec3::Zero());
  return e.norm();
}

}  // namespace

double BodyPrimitive::bounding_radius_m() const {
  switch (kind) {
    case Box: return 0.5 * size_m.norm();
    case Cylinder: return std::hypot(radius_m, 0.5 * length_m);
    case Sphere: return radius_m;
  }
  return 0.0;
}

std::vector<std::string> BodyPrimitive::validate() const {
  std::vector<std::string> p;
  const std::string f = name.empty() ? std::string("part") : name;
  if (!all_finite(T_B_P.p_W) || !all_finite(T_B_P.q_W_B) ||
      std::abs(T_B_P.q_W_B.norm() - 1.0) > kQuatNormTolerance)
    p.push_back(f + ".T_B_P must be finite with a unit quaternion, got p (" + format_number(T_B_P.p_W.x()) +
                ", " + format_number(T_B_P.p_W.y()) + ", " + format_number(T_B_P.p_W.z()) + "), |q| " +
                format_number(T_B_P.q_W_B.norm()));
  switch (kind) {
    case Box:
      if (!all_finite(size_m) || (size_m.array() <= 0.0).any())
        p.push_back(f + ".size_m must be finite and > 0 on every axis, got (" + format_number(size_m.x()) +
                    ", " + format_number(size_m.y()) + ", " + format_number(size_m.z()) + ")");
      break;
    case Cylinder:
      if (!std::isfinite(length_m) || length_m <= 0.0)
        p.push_back(f + ".length_m must be finite and > 0, got " + format_number(length_m));
      [[fallthrough]];
    case Sphere:
      if (!std::isfinite(radius_m) || radius_m <= 0.0)
        p.push_back(f + ".radius_m must be finite and > 0, got " + format_number(radius_m));
      break;
    default: p.push_back(f + ".kind is not Box, Cylinder or Sphere");
  }
  return p;
}

std::vector<Vec3> BodyGeometry::omnicopter_rotor_centers_B() {
  std::vector<Vec3> c(omnicopter::kRotorCount);
  for (int k = 0; k < omnicopter::kRotorCount; ++k) c[k] = omnicopter::body_rotor_center_B(k);
  return c;
}

BodyGeometry BodyGeometry::omnicopter_default(const std::vector<Vec3>& rotor_axes_B) {
  std::vector<std::string> problems;
  if (rotor_axes_B.size() != static_cast<std::size_t>(omnicopter::kRotorCount))
    problems.push_back("rotor_axes_B must have " + std::to_string(omnicopter::kRotorCount) + " entries, got " +
                       std::to_string(rotor_axes_B.size()));
  for (std::size_t k = 0; k < rotor_axes_B.size(); ++k)
    if (!all_finite(rotor_axes_B[k]) || rotor_axes_B[k].norm() < 1e-9)
      problems.push_back("rotor_axes_B[" + std::to_string(k) + "] must be finite and non-zero, got (" +
                         format_number(rotor_axes_B[k].x()) + ", " + format_number(rotor_axes_B[k].y()) + ", " +
                         format_number(rotor_axes_B[k].z()) + ")");
  throw_if_invalid(problems, "BodyGeometry::omnicopter_default");

  BodyGeometry g;
  BodyPrimitive body;
  body.kind = BodyPrimitive::Box;
  body.size_m = omnicopter::body_box_size_m();
  body.name = "body";
  g.parts.push_back(body);
  const auto centers = omnicopter_rotor_centers_B();
  for (int k = 0; k < omnicopter::kRotorCount; ++k) {
    BodyPrimitive arm;
    arm.kind = BodyPrimitive::Box;
    const double len = centers[k].norm();
    arm.size_m = Vec3(omnicopter::kArmWidth_m, omnicopter::kArmWidth_m, len);
    arm.T_B_P.p_W = 0.5 * centers[k];
    arm.T_B_P.q_W_B = Quat::FromTwoVectors(Vec3::UnitZ(), centers[k]).normalized();
    arm.name = "arm" + std::to_string(k);
    g.parts.push_back(arm);
  }
  for (int k = 0; k < omnicopter::kRotorCount; ++k) {
    BodyPrimitive rotor;
    rotor.kind = BodyPrimitive::Cylinder;
    rotor.radius_m = omnicopter::kRotorDiscRadius_m;
    rotor.length_m = omnicopter::kRotorDiscThickness_m;
    rotor.T_B_P.p_W = centers[k];
    rotor.T_B_P.q_W_B = Quat::FromTwoVectors(Vec3::UnitZ(), rotor_axes_B[k].normalized()).normalized();
    rotor.name = "rotor" + std::to_string(k);
    g.parts.push_back(rotor);
  }
  return g;
}

double BodyGeometry::bounding_radius_m() const {
  double r = 0.0;
  for (const auto& p : parts) r = std::max(r, p.T_B_P.p_W.norm() + p.bounding_radius_m());
  return r;
}

std::vector<std::string> BodyGeometry::validate() const {
  std::vector<std::string> p;
  if (parts.empty()) p.push_back("parts: at least one primitive is required, got none");
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (auto& e : parts[i].validate()) p.push_back("parts[" + std::to_string(i) + "] " + e);
  return p;
}

struct GroundTruthChecker::Impl {
  struct Part {
    GeomPtr geom;
    Pose T_B_P;
    double radius_m;
  };
  struct Object {
    int id;
    ObjectKind kind;
    std::size_t index;
    GeomPtr geom;
    fcl::Transform3d tf_W;  // static objects only
    Vec3 lo_W, hi_W;        // static objects only
    fcl::Transform3d tf_now = fcl::Transform3d::Identity();  // scratch: pose at check time
    Vec3 lo_now = Vec3::Zero(), hi_now = Vec3::Zero();       // scratch: AABB at check time
  };

  BodyGeometry body;
  const World* world;
  double cap_m;
  double body_radius_m;
  std::vector<Part> parts;
  std::vector<Object> objects;
  std::vector<fcl::Transform3d> part_tf_W;  // scratch, per part
  std::vector<Vec3> part_center_W;          // scratch, per part
  std::vector<std::pair<double, std::size_t>> obj_order;   // scratch: (lower bound, object)
  std::vector<std::pair<double, std::size_t>> part_order;  // scratch: (lower bound, part)
  GeomPtr body_sphere;                                     // bounding sphere about the origin
  std::uint64_t built_revision = 0;
  Solver solver;
  fcl::DistanceRequestd request;

  Impl(BodyGeometry b, const World& w, double cap) : body(std::move(b)), world(&w), cap_m(cap) {
    auto problems = body.validate();
    if (!std::isfinite(cap) || cap <= 0.0)
      problems.push_back("distance_cap_m must be finite and > 0, got " + format_number(cap));
    throw_if_invalid(problems, "GroundTruthChecker");
    body_radius_m = body.bounding_radius_m();
    for (const auto& p : body.parts) {
      GeomPtr g;
      switch (p.kind) {
        case BodyPrimitive::Box:
          g = std::make_shared<fcl::Boxd>(p.size_m.x(), p.size_m.y(), p.size_m.z());
          break;
        case BodyPrimitive::Cylinder:
          g = std::make_shared<fcl::Cylinderd>(p.radius_m, p.length_m);
          break;
        case BodyPrimitive::Sphere: g = std::make_shared<fcl::Sphered>(p.radius_m); break;
      }
      parts.push_back({g, p.T_B_P, p.bounding_radius_m()});
    }
    part_tf_W.resize(parts.size());
    part_center_W.resize(parts.size());
    part_order.resize(parts.size());
    body_sphere = std::make_shared<fcl::Sphered>(body_radius_m);
    solver.distance_tolerance = 1e-9;
    solver.max_distance_iterations = 1000;
    request.distance_tolerance = 1e-9;
    build();
  }

  void build() {
    objects.clear();
    const World& w = *world;
    for (std::size_t i = 0; i < w.static_meshes().size(); ++i) {
      const auto& s = w.static_meshes()[i];
      if (s.mesh_W.triangles.empty()) continue;
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> verts(s.mesh_W.vertices_W.begin(), s.mesh_W.vertices_W.end());
      std::vector<fcl::Triangle> tris;
      tris.reserve(s.mesh_W.triangles.size());
      for (const auto& t : s.mesh_W.triangles) tris.emplace_back(t[0], t[1], t[2]);
      bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(verts.size()));
      bvh->addSubModel(verts, tris);
      bvh->endModel();
      bvh->computeLocalAABB();
      objects.push_back({s.id, ObjectKind::StaticMesh, i, bvh, fcl::Transform3d::Identity(),
                         s.bounds_W[0], s.bounds_W[1]});
    }
    for (std::size_t i = 0; i < w.boxes().size(); ++i) {
      const auto& b = w.boxes()[i];
      const Vec3 h = b.q_W_O.toRotationMatrix().cwiseAbs() * (0.5 * b.size_m);
      objects.push_back({b.id, ObjectKind::Box, i,
                         std::make_shared<fcl::Boxd>(b.size_m.x(), b.size_m.y(), b.size_m.z()),
                         to_fcl(b.center_W, b.q_W_O), b.center_W - h, b.center_W + h});
    }
    for (std::size_t i = 0; i < w.moving_spheres().size(); ++i) {
      const auto& s = w.moving_spheres()[i];
      objects.push_back({s.id, ObjectKind::MovingSphere, i, std::make_shared<fcl::Sphered>(s.radius_m),
                         fcl::Transform3d::Identity(), Vec3::Zero(), Vec3::Zero()});
    }
    for (std::size_t i = 0; i < w.moving_boxes().size(); ++i) {
      const auto& b = w.moving_boxes()[i];
      objects.push_back({b.id, ObjectKind::MovingBox, i,
                         std::make_shared<fcl::Boxd>(b.size_m.x(), b.size_m.y(), b.size_m.z()),
                         fcl::Transform3d::Identity(), Vec3::Zero(), Vec3::Zero()});
    }
    obj_order.resize(objects.size());
    built_revision = w.structure_revision();
  }

  // Current pose and AABB of object o (moving ones from the world's current time).
  void pose_of(const Object& o, fcl::Transform3d& tf, Vec3& lo, Vec3& hi) const {
    const World& w = *world;
    if (o.kind == ObjectKind::MovingSphere) {
      const auto& s = w.moving_spheres()[o.index];
      tf = fcl::Transform3d::Identity();
      tf.translation() = s.p_W;
      lo = s.p_W - Vec3::Constant(s.radius_m);
      hi = s.p_W + Vec3::Constant(s.radius_m);
    } else if (o.kind == ObjectKind::MovingBox) {
      const auto& b = w.moving_boxes()[o.index];
      tf = to_fcl(b.p_W, b.q_W_O);
      const Vec3 h = b.q_W_O.toRotationMatrix().cwiseAbs() * (0.5 * b.size_m);
      lo = b.p_W - h;
      hi = b.p_W + h;
    } else {
      tf = o.tf_W;
      lo = o.lo_W;
      hi = o.hi_W;
    }
  }

  GroundTruthResult check(const Pose& T_W_B_in) {
    if (world->structure_revision() != built_revision) build();
    Pose T_W_B{T_W_B_in.p_W, T_W_B_in.q_W_B.normalized()};
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const Pose T_W_P = T_W_B.compose(parts[i].T_B_P);
      part_tf_W[i] = to_fcl(T_W_P.p_W, T_W_P.q_W_B);
      part_center_W[i] = T_W_P.p_W;
    }
    GroundTruthResult res;
    res.min_distance_m = cap_m;
    double best = cap_m;

    // Broad phase: objects whose AABB may be nearer than the cap, nearest lower bound first.
    std::size_t n_obj = 0;
    for (std::size_t k = 0; k < objects.size(); ++k) {
      Object& o = objects[k];
      pose_of(o, o.tf_now, o.lo_now, o.hi_now);
      const double lb = point_aabb_distance(T_W_B.p_W, o.lo_now, o.hi_now) - body_radius_m;
      if (lb < best) obj_order[n_obj++] = {lb, k};
    }
    std::sort(obj_order.begin(), obj_order.begin() + static_cast<std::ptrdiff_t>(n_obj));
    fcl::Transform3d tf_body = fcl::Transform3d::Identity();
    tf_body.translation() = T_W_B.p_W;

    for (std::size_t j = 0; j < n_obj; ++j) {
      if (obj_order[j].first >= best) break;
      const Object& o = objects[obj_order[j].second];
      // A mesh's AABB says little (a room encloses the vehicle): bound it with the distance
      // from the body's bounding sphere (exact sphere-triangle tests, pruned at `best`).
      if (o.kind == ObjectKind::StaticMesh) {
        fcl::DistanceResultd r(best);
        fcl::distance<Solver>(body_sphere.get(), tf_body, o.geom.get(), o.tf_now, &solver, request, r);
        if (r.min_distance >= best) continue;
      }
      std::size_t n_part = 0;
      for (std::size_t i = 0; i < parts.size(); ++i) {
        const double lb = point_aabb_distance(part_center_W[i], o.lo_now, o.hi_now) - parts[i].radius_m;
        if (lb < best) part_order[n_part++] = {lb, i};
      }
      std::sort(part_order.begin(), part_order.begin() + static_cast<std::ptrdiff_t>(n_part));
      for (std::size_t m = 0; m < n_part; ++m) {
        if (part_order[m].first >= best) break;
        const std::size_t i = part_order[m].second;
        fcl::DistanceResultd r(best);
        fcl::distance<Solver>(parts[i].geom.get(), part_tf_W[i], o.geom.get(), o.tf_now, &solver,
                              request, r);
        const double d = r.min_distance;
        if (d <= 0.0) {
          res.contact = true;
          res.min_distance_m = 0.0;
          res.closest_object_id = o.id;
          res.closest_part = static_cast<int>(i);
          return res;
        }
        if (d < best) {
          best = d;
          res.min_distance_m = d;
          res.closest_object_id = o.id;
          res.closest_part = static_cast<int>(i);
        }
      }
    }
    return res;
  }
};

GroundTruthChecker::GroundTruthChecker(BodyGeometry body, const World& world, double distance_cap_m)
    : impl_(std::make_unique<Impl>(std::move(body), world, distance_cap_m)) {}
GroundTruthChecker::~GroundTruthChecker() = default;
GroundTruthChecker::GroundTruthChecker(GroundTruthChecker&&) noexcept = default;
GroundTruthChecker& GroundTruthChecker::operator=(GroundTruthChecker&&) noexcept = default;

GroundTruthResult GroundTruthChecker::check(const Pose& T_W_B) { return impl_->check(T_W_B); }
const BodyGeometry& GroundTruthChecker::body() const { return impl_->body; }
double GroundTruthChecker::distance_cap_m() const { return impl_->cap_m; }

}  // namespace omnidwa::sim

namespace omnidwa::sim {

std::vector<std::string> GroundTruthSkipParams::validate(const std::string& prefix) const {
  std::vector<std::string> p;
  auto check = [&](const char* n, double v, bool allow_zero) {
    if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
      p.push_back(prefix + n + (allow_zero ? " must be finite and >= 0, got " : " must be finite and > 0, got ") +
                  format_number(v));
  };
  check("tolerance_m", tolerance_m, true);
  check("tolerance_fraction", tolerance_fraction, true);
  if (std::isfinite(tolerance_fraction) && tolerance_fraction >= 1.0)
    p.push_back(prefix + "tolerance_fraction must be < 1, got " + format_number(tolerance_fraction));
  check("contact_band_m", contact_band_m, false);
  check("max_interval_s", max_interval_s, false);
  return p;
}

GroundTruthMonitor::GroundTruthMonitor(BodyGeometry body, const World& world, double distance_cap_m,
                                       GroundTruthSkipParams params)
    : checker_(std::move(body), world, distance_cap_m), world_(&world), params_(params) {
  throw_if_invalid(params_.validate(), "GroundTruthMonitor");
  body_radius_m_ = checker_.body().bounding_radius_m();
  window_min_m_ = min_m_ = checker_.distance_cap_m();
  step_.result.min_distance_m = checker_.distance_cap_m();
  step_.lower_bound_m = 0.0;
}

void GroundTruthMonitor::start_window() { window_min_m_ = checker_.distance_cap_m(); }

double GroundTruthMonitor::lower_bound(const Pose& T_W_B) const {
  const double d0 = step_.result.min_distance_m;
  // Largest displacement of any body point between T0 and T: |dp| + |(R0^T R - I) x| with
  // |x| <= R_max, and |(R0^T R - I) x| <= 2 sin(theta / 2) |x| = 2 |vec(q0^-1 q)| |x|.
  const Quat dq = T0_.q_W_B.conjugate() * T_W_B.q_W_B;
  const double body_move = (T_W_B.p_W - T0_.p_W).norm() + 2.0 * dq.vec().norm() * body_radius_m_;
  double lb = d0 - body_move;  // static objects (and every object, if nothing moved)
  const World& w = *world_;
  std::size_t k = 0;
  for (const auto& s : w.moving_spheres()) {
    const double moved = (s.p_W - moving0_W_[k++]).norm();
    if (moved == 0.0) continue;
    // The body lies in the ball of radius R_max about its origin.
    lb = std::min(lb, std::max(d0 - body_move - moved, (s.p_W - T_W_B.p_W).norm() - s.radius_m - body_radius_m_));
  }
  for (const auto& b : w.moving_boxes()) {
    const double moved = (b.p_W - moving0_W_[k++]).norm();
    if (moved == 0.0) continue;
    const Vec3 h = b.q_W_O.toRotationMatrix().cwiseAbs() * (0.5 * b.size_m);
    const Vec3 e = ((b.p_W - T_W_B.p_W).cwiseAbs() - h).cwiseMax(Vec3::Zero());
    lb = std::min(lb, std::max(d0 - body_move - moved, e.norm() - body_radius_m_));
  }
  return lb;
}

const GroundTruthStep& GroundTruthMonitor::update(const Pose& T_W_B_in) {
  ++updates_;
  const World& w = *world_;
  const Pose T_W_B{T_W_B_in.p_W, T_W_B_in.q_W_B.normalized()};
  bool exact = !params_.enabled || !have_exact_ || w.structure_revision() != revision0_ ||
               std::abs(w.time_s() - t0_s_) >= params_.max_interval_s;
  double lb = 0.0;
  if (!exact) {
    lb = lower_bound(T_W_B);
    const double r = window_min_m_;
    const double tol = std::max(params_.tolerance_m, params_.tolerance_fraction * r);
    // Skip only if the bound proves clearance above the contact band AND no new window
    // minimum below r - tol(r) is possible.
    exact = !(lb > params_.contact_band_m && lb >= r - tol);
  }
  step_.exact = exact;
  if (!exact) {
    step_.lower_bound_m = lb;
    return step_;
  }
  ++exact_checks_;
  step_.result = checker_.check(T_W_B);
  step_.lower_bound_m = step_.result.min_distance_m;
  window_min_m_ = std::min(window_min_m_, step_.result.min_distance_m);
  min_m_ = std::min(min_m_, step_.result.min_distance_m);
  have_exact_ = true;
  T0_ = T_W_B;
  t0_s_ = w.time_s();
  revision0_ = w.structure_revision();
  moving0_W_.clear();  // capacity kept: no allocation once the object count is stable
  for (const auto& s : w.moving_spheres()) moving0_W_.push_back(s.p_W);
  for (const auto& b : w.moving_boxes()) moving0_W_.push_back(b.p_W);
  return step_;
}

}  // namespace omnidwa::sim
