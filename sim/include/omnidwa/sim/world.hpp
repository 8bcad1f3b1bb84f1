#pragma once
// The simulated world: what is really there, in the world frame W (z-up).
//
// Objects, each with an id (0, 1, 2, ... in the order added, shared by every kind) and a kind:
//  - static meshes: `known` ones are the planner's map (the scenario runner hands them to the
//    planner as STL files, see known_map_mesh_W()); unknown ones exist only in the world;
//  - boxes: solid oriented boxes, known or not (a known box is part of known_map_mesh_W());
//  - moving spheres and boxes: constant velocity v_W from t_start_s, never in the map:
//    p(t) = p0_W for t < t_start_s, p0_W + v_W (t - t_start_s) for t >= t_start_s.
// advance_to(t) sets the world time and every moving object's current position.
//
// Consumers (DepthCamera, GroundTruthChecker) keep a reference to the World and read the
// current moving poses at query time; they notice objects added later through
// structure_revision(). Not thread-safe for writes; const reads may be shared.
#include <array>
#include <cstdint>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/mesh.hpp"

namespace omnidwa::sim {

enum class ObjectKind { StaticMesh, Box, MovingSphere, MovingBox };

//! "static_mesh", "box", "moving_sphere", "moving_box".
const char* to_string(ObjectKind kind);

struct StaticMeshObject {
  int id = -1;
  TriangleMesh mesh_W;
  bool known = true;
  std::array<Vec3, 2> bounds_W;  //!< axis-aligned bounds of mesh_W (lo, hi)
};

//! A solid box: centre, full extents [m] and orientation of the box frame O in W.
struct BoxObject {
  int id = -1;
  Vec3 center_W = Vec3::Zero();
  Vec3 size_m = Vec3::Ones();
  Quat q_W_O = Quat::Identity();
  bool known = false;
};

//! Constant-velocity motion from t_start_s; before t_start_s the object waits at p0_W.
struct LinearMotion {
  Vec3 p0_W = Vec3::Zero();
  Vec3 v_W = Vec3::Zero();  //!< [m/s]
  double t_start_s = 0.0;
  Vec3 position_at(double t_s) const {
    return t_s >= t_start_s ? Vec3(p0_W + v_W * (t_s - t_start_s)) : p0_W;
  }
  Vec3 velocity_at(double t_s) const { return t_s >= t_start_s ? v_W : Vec3::Zero(); }
};

struct MovingSphere {
  int id = -1;
  LinearMotion motion;
  double radius_m = 0.0;
  Vec3 p_W = Vec3::Zero();  //!< centre at the world's current time
};

//! A solid box translating (not rotating) with constant velocity; q_W_O is fixed.
struct MovingBox {
  int id = -1;
  LinearMotion motion;
  Vec3 size_m = Vec3::Ones();
  Quat q_W_O = Quat::Identity();
  Vec3 p_W = Vec3::Zero();  //!< centre at the world's current time
};

//! Where an id lives: its kind and its index in that kind's list.
struct ObjectRef {
  ObjectKind kind = ObjectKind::StaticMesh;
  std::size_t index = 0;
};

class World {
 public:
  //! Adds a triangle mesh (world-frame vertices). Throws std::invalid_argument for a
  //! non-finite vertex or an out-of-range index. Returns its id.
  int add_static_mesh(TriangleMesh mesh_W, bool known = true);
  //! Adds a solid box (full extents size_m > 0, orientation normalised). Returns its id.
  int add_box(const Vec3& center_W, const Vec3& size_m, const Quat& q_W_O = Quat::Identity(),
              bool known = false);
  //! Adds a sphere moving at v_W from t_start_s (radius > 0). Returns its id.
  int add_moving_sphere(const Vec3& p0_W, const Vec3& v_W, double radius_m,
                        double t_start_s = 0.0);
  //! Adds a solid box translating at v_W from t_start_s. Returns its id.
  int add_moving_box(const Vec3& p0_W, const Vec3& v_W, const Vec3& size_m,
                     const Quat& q_W_O = Quat::Identity(), double t_start_s = 0.0);

  //! Sets the world time [s] (forwards or backwards: positions are a function of time) and
  //! updates every moving object's p_W. Throws std::invalid_argument if t_s is not finite.
  //! Does not allocate.
  void advance_to(double t_s);
  double time_s() const { return time_s_; }

  const std::vector<StaticMeshObject>& static_meshes() const { return static_meshes_; }
  const std::vector<BoxObject>& boxes() const { return boxes_; }
  const std::vector<MovingSphere>& moving_spheres() const { return moving_spheres_; }
  const std::vector<MovingBox>& moving_boxes() const { return moving_boxes_; }

  std::size_t object_count() const { return refs_.size(); }
  //! Kind and per-kind index of `id`; throws std::out_of_range for an unknown id.
  ObjectRef ref(int id) const;
  ObjectKind kind(int id) const { return ref(id).kind; }
  //! True for known static meshes and known boxes (the planner's map).
  bool is_known(int id) const;

  //! The planner's map: every known static mesh plus every known box as a 12-triangle mesh.
  TriangleMesh known_map_mesh_W() const;
  //! Everything static (known or not) as one mesh; moving objects excluded.
  TriangleMesh static_mesh_W() const;

  //! Incremented by every add_*; consumers rebuild their structures when it changes.
  std::uint64_t structure_revision() const { return revision_; }

 private:
  int next_ref(ObjectKind kind, std::size_t index);

  std::vector<StaticMeshObject> static_meshes_;
  std::vector<BoxObject> boxes_;
  std::vector<MovingSphere> moving_spheres_;
  std::vector<MovingBox> moving_boxes_;
  std::vector<ObjectRef> refs_;  // indexed by id
  double time_s_ = 0.0;
  std::uint64_t revision_ = 0;
};

}  // namespace omnidwa::sim
