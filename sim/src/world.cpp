#include "omnidwa/sim/world.hpp"
#include "omnidwa/validation.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

#include "omnidwa/vehicle.hpp"  // throw_if_invalid

namespace omnidwa::sim {
namespace {


std::string vec(const Vec3& v) {
  std::string s("(");
  s.append(format_number(v.x())).append(", ").append(format_number(v.y())).append(", ").append(format_number(v.z())).append(")");
  return s;
}

void check_vec(std::vector<std::string>& p, const std::string& field, const Vec3& v) {
  if (!all_finite(v)) p.push_back(field + " must be finite, got " + vec(v));
}

void check_size(std::vector<std::string>& p, const std::string& field, const Vec3& s) {
  if (!all_finite(s) || (s.array() <= 0.0).any())
    p.push_back(field + " must be finite and > 0 on every axis, got " + vec(s));
}

void check_quat(std::vector<std::string>& p, const std::string& field, const Quat& q) {
  if (!all_finite(q) || q.norm() < 1e-9)
    p.push_back(field + " must be a finite non-zero quaternion, got (w " + format_number(q.w()) + ", x " +
                format_number(q.x()) + ", y " + format_number(q.y()) + ", z " + format_number(q.z()) + ")");
}

void check_time(std::vector<std::string>& p, const std::string& field, double t) {
  if (!std::isfinite(t)) p.push_back(field + " must be finite, got " + format_number(t));
}

}  // namespace

const char* to_string(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::StaticMesh: return "static_mesh";
    case ObjectKind::Box: return "box";
    case ObjectKind::MovingSphere: return "moving_sphere";
    case ObjectKind::MovingBox: return "moving_box";
  }
  return "unknown";
}

int World::next_ref(ObjectKind kind, std::size_t index) {
  refs_.push_back({kind, index});
  ++revision_;
  return static_cast<int>(refs_.size() - 1);
}

int World::add_static_mesh(TriangleMesh mesh_W, bool known) {
  std::vector<std::string> p;
  for (std::size_t i = 0; i < mesh_W.vertices_W.size(); ++i)
    if (!all_finite(mesh_W.vertices_W[i])) {
      p.push_back("mesh.vertices_W[" + std::to_string(i) + "] must be finite, got " +
                  vec(mesh_W.vertices_W[i]));
      break;
    }
  const auto bad_index = [&](const std::array<std::uint32_t, 3>& t) {
    return t[0] >= mesh_W.vertices_W.size() || t[1] >= mesh_W.vertices_W.size() ||
           t[2] >= mesh_W.vertices_W.size();
  };
  for (std::size_t i = 0; i < mesh_W.triangles.size(); ++i)
    if (bad_index(mesh_W.triangles[i])) {  // report the first one only
      const auto& t = mesh_W.triangles[i];
      p.push_back("mesh.triangles[" + std::to_string(i) + "] = (" + std::to_string(t[0]) + ", " +
                  std::to_string(t[1]) + ", " + std::to_string(t[2]) + ") indexes past the " +
                  std::to_string(mesh_W.vertices_W.size()) + " vertices");
      break;
    }
  throw_if_invalid(p, "World::add_static_mesh");
  StaticMeshObject o;
  o.bounds_W = mesh_W.bounds();
  o.mesh_W = std::move(mesh_W);
  o.known = known;
  o.id = next_ref(ObjectKind::StaticMesh, static_meshes_.size());
  static_meshes_.push_back(std::move(o));
  return static_meshes_.back().id;
}

int World::add_box(const Vec3& center_W, const Vec3& size_m, const Quat& q_W_O, bool known) {
  std::vector<std::string> p;
  check_vec(p, "center_W", center_W);
  check_size(p, "size_m", size_m);
  check_quat(p, "q_W_O", q_W_O);
  throw_if_invalid(p, "World::add_box");
  BoxObject o;
  o.center_W = center_W;
  o.size_m = size_m;
  o.q_W_O = q_W_O.normalized();
  o.known = known;
  o.id = next_ref(ObjectKind::Box, boxes_.size());
  boxes_.push_back(o);
  return o.id;
}

int World::add_moving_sphere(const Vec3& p0_W, const Vec3& v_W, double radius_m,
                             double t_start_s) {
  std::vector<std::string> p;
  check_vec(p, "p0_W", p0_W);
  check_vec(p, "v_W", v_W);
  if (!std::isfinite(radius_m) || radius_m <= 0.0)
    p.push_back("radius_m must be finite and > 0, got " + format_number(radius_m));
  check_time(p, "t_start_s", t_start_s);
  throw_if_invalid(p, "World::add_moving_sphere");
  MovingSphere o;
  o.motion = {p0_W, v_W, t_start_s};
  o.radius_m = radius_m;
  o.p_W = o.motion.position_at(time_s_);
  o.id = next_ref(ObjectKind::MovingSphere, moving_spheres_.size());
  moving_spheres_.push_back(o);
  return o.id;
}

int World::add_moving_box(const Vec3& p0_W, const Vec3& v_W, const Vec3& size_m,
                          const Quat& q_W_O, double t_start_s) {
  std::vector<std::string> p;
  check_vec(p, "p0_W", p0_W);
  check_vec(p, "v_W", v_W);
  check_size(p, "size_m", size_m);
  check_quat(p, "q_W_O", q_W_O);
  check_time(p, "t_start_s", t_start_s);
  throw_if_invalid(p, "World::add_moving_box");
  MovingBox o;
  o.motion = {p0_W, v_W, t_start_s};
  o.size_m = size_m;
  o.q_W_O = q_W_O.normalized();
  o.p_W = o.motion.position_at(time_s_);
  o.id = next_ref(ObjectKind::MovingBox, moving_boxes_.size());
  moving_boxes_.push_back(o);
  return o.id;
}

void World::advance_to(double t_s) {
  if (!std::isfinite(t_s))
    throw std::invalid_argument("World::advance_to: t_s must be finite, got " + format_number(t_s));
  time_s_ = t_s;
  for (auto& s : moving_spheres_) s.p_W = s.motion.position_at(t_s);
  for (auto& b : moving_boxes_) b.p_W = b.motion.position_at(t_s);
}

ObjectRef World::ref(int id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= refs_.size())
    throw std::out_of_range("World: no object with id " + std::to_string(id) + " (" +
                            std::to_string(refs_.size()) + " objects)");
  return refs_[static_cast<std::size_t>(id)];
}

bool World::is_known(int id) const {
  const ObjectRef r = ref(id);
  if (r.kind == ObjectKind::StaticMesh) return static_meshes_[r.index].known;
  if (r.kind == ObjectKind::Box) return boxes_[r.index].known;
  return false;
}

TriangleMesh World::known_map_mesh_W() const {
  TriangleMesh m;
  for (const auto& s : static_meshes_)
    if (s.known) m.append(s.mesh_W);
  for (const auto& b : boxes_)
    if (b.known) m.append(make_box(b.center_W, b.size_m, b.q_W_O));
  return m;
}

TriangleMesh World::static_mesh_W() const {
  TriangleMesh m;
  for (const auto& s : static_meshes_) m.append(s.mesh_W);
  for (const auto& b : boxes_) m.append(make_box(b.center_W, b.size_m, b.q_W_O));
  return m;
}

}  // namespace omnidwa::sim
