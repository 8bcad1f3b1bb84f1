#pragma once
// The vehicle's TRUE geometry (boxes, cylinders, spheres; distinct from the planner's sphere
// approximation) and the ground-truth collision / clearance check against the World with FCL
// 0.7 (kept private: pimpl).
#include <memory>
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/sim/world.hpp"

namespace omnidwa::sim {

//! One solid primitive of the body, in its own frame P placed at T_B_P. A box is centred on
//! P with full extents size_m; a cylinder is centred on P with its axis along P's z, radius
//! radius_m and full height length_m; a sphere is centred on P with radius radius_m.
struct BodyPrimitive {
  enum Kind { Box, Cylinder, Sphere };
  Kind kind = Box;
  Pose T_B_P;
  Vec3 size_m = Vec3::Zero();  //!< Box: full extents [m]
  double radius_m = 0.0;       //!< Cylinder, Sphere [m]
  double length_m = 0.0;       //!< Cylinder: full height along P's z [m]
  std::string name;            //!< e.g. "body", "arm3", "rotor3" (diagnostics)

  //! Radius of the sphere about P's origin enclosing the primitive [m].
  double bounding_radius_m() const;
  std::vector<std::string> validate() const;
};

struct BodyGeometry {
  std::vector<BodyPrimitive> parts;

  //! Default omnicopter: central box 0.47 x 0.47 x 0.25 m at the origin; eight rotors whose
  //! centres lie 0.45 m from the body z axis at azimuths 22.5 + 45 k deg (k = 0..7), at
  //! z = +0.10 m for even k and -0.10 m for odd k; eight arms (boxes 0.03 x 0.03 x length, their
  //! length along the segment from the origin to each rotor centre, length = |rotor centre|);
  //! eight rotor discs (cylinders r = 0.10 m, height 0.02 m) centred on the rotor centres with
  //! their axis along rotor_axes_B[k] (normalised; 8 entries; default body z for each).
  //! Parts order: body, arm0..arm7, rotor0..rotor7. Throws std::invalid_argument for a wrong
  //! count or a zero / non-finite axis.
  static BodyGeometry omnicopter_default(
      const std::vector<Vec3>& rotor_axes_B = std::vector<Vec3>(8, Vec3::UnitZ()));
  //! The eight rotor centres of omnicopter_default() in B [m].
  static std::vector<Vec3> omnicopter_rotor_centers_B();

  //! Radius of the sphere about the body origin enclosing every part [m].
  double bounding_radius_m() const;
  //! Every problem (at least one part; every part valid), naming field and value.
  std::vector<std::string> validate() const;
};

struct GroundTruthResult {
  bool contact = false;
  //! min over world objects of the distance to the body, capped: min(cap, d). 0 on contact.
  double min_distance_m = 0.0;
  int closest_object_id = -1;  //!< -1 when nothing is nearer than the cap
  int closest_part = -1;       //!< index into BodyGeometry::parts, -1 with the id
};

class GroundTruthChecker {
 public:
  //! Builds the FCL objects once: body primitives, an OBBRSS BVH per static mesh, a box per
  //! box, a sphere / box per moving object (posed from the World at check time). `world`
  //! must outlive the checker. distance_cap_m: distances are exact below it, reported as the
  //! cap above it (must be finite and > 0). Throws std::invalid_argument for a bad body/cap.
  GroundTruthChecker(BodyGeometry body, const World& world, double distance_cap_m = 2.0);
  ~GroundTruthChecker();
  GroundTruthChecker(GroundTruthChecker&&) noexcept;
  GroundTruthChecker& operator=(GroundTruthChecker&&) noexcept;
  GroundTruthChecker(const GroundTruthChecker&) = delete;
  GroundTruthChecker& operator=(const GroundTruthChecker&) = delete;

  //! Contact and capped clearance of the body at T_W_B against every world object at the
  //! world's current time. Broad phase: an object is skipped when its AABB is farther than
  //! (current best + body bounding radius), a part when the AABB is farther than (current best
  //! + part bounding radius); exact FCL distance (libccd GJK, tolerance 1e-9) otherwise, with
  //! the BVH traversal bounded by the current best; a static mesh is first bounded by its
  //! distance to the body's bounding sphere. Returns at the first contact. Our code does not
  //! allocate (scratch is preallocated) unless objects were added to the world since the last
  //! call (then it rebuilds); FCL itself allocates a few small blocks per narrow-phase call
  //! (libccd support objects). Not thread-safe (one checker per thread).
  GroundTruthResult check(const Pose& T_W_B);

  const BodyGeometry& body() const;
  double distance_cap_m() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omnidwa::sim
