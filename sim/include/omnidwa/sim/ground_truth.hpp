#pragma once
// The vehicle's TRUE geometry (boxes, cylinders, spheres; distinct from the planner's sphere
// approximation) and the ground-truth collision / clearance check against the World with FCL
// 0.7 (kept private: pimpl).
#include <cstdint>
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

  //! Default omnicopter (the numbers of omnicopter.hpp): central box 0.47 x 0.47 x 0.25 m
  //! at the origin; eight rotors whose centres lie 0.45 m from the body z axis at azimuths
  //! 22.5 + 45 k deg (k = 0..7), at z = +0.10 m for even k and -0.10 m for odd k; eight arms
  //! (boxes 0.03 x 0.03 x length, their length along the segment from the origin to each
  //! rotor centre, length = |rotor centre|); eight rotor discs (cylinders r = 0.10 m, height
  //! 0.02 m) centred on the rotor centres with their axis along rotor_axes_B[k] (normalised;
  //! 8 entries; default body z for each).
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

//! When GroundTruthMonitor may skip the exact check (docs/simulator.md, "Conservative
//! skipping"). With `enabled`, the exact FCL check runs at a step only when the rigorous
//! lower bound L on the clearance (from the last exact check and the motion since) is at or
//! below max(contact_band_m, r - tol(r)), r = the window's smallest exact clearance so far,
//! tol(r) = max(tolerance_m, tolerance_fraction * r); or when max_interval_s of world time
//! passed since the last exact check; or when objects were added to the world. Guarantees:
//! every contact is reported at the step it starts (L > contact_band_m > 0 proves clearance);
//! a window's reported minimum m (the smallest exact clearance in it) satisfies
//! m_true <= m <= m_true + max(tolerance_m, tolerance_fraction * m).
struct GroundTruthSkipParams {
  bool enabled = true;               //!< false: an exact check at every update (no skipping)
  double tolerance_m = 0.005;        //!< absolute part of the min-clearance tolerance [m]
  double tolerance_fraction = 0.05;  //!< relative part of the min-clearance tolerance
  double contact_band_m = 0.02;      //!< exact check whenever L <= this [m] (> 0)
  double max_interval_s = 0.5;       //!< exact check at least this often (world time) [s]
  //! Every problem (tolerances finite and >= 0, band and interval finite and > 0), naming the
  //! field with `prefix` (e.g. "simulation.ground_truth_").
  std::vector<std::string> validate(const std::string& prefix = "") const;
};

//! One update of GroundTruthMonitor.
struct GroundTruthStep {
  bool exact = false;  //!< an exact check ran at this update (`result` is fresh)
  //! The exact result when `exact`; otherwise the last exact result (stale, for diagnostics).
  GroundTruthResult result;
  //! A rigorous lower bound on the capped clearance at this update (the exact value when
  //! `exact`); > contact_band_m at every skipped update.
  double lower_bound_m = 0.0;
};

//! Ground truth along a trajectory: call update() once per simulation step with the body
//! pose at the world's current time. Runs GroundTruthChecker::check() only when the
//! conservative bound cannot rule out a contact or a new window minimum (see
//! GroundTruthSkipParams); otherwise returns the bound. The bound after an exact check at
//! (T0, t0) with capped clearance d0, at (T, t):
//!   body motion  D_b = |p - p0| + 2 |vec(q0^-1 q)| R_max   (>= every body point's displacement;
//!                      2 |vec| = 2 sin(theta / 2), R_max = body bounding radius)
//!   static part  >= d0 - D_b
//!   moving j     >= max(d0 - D_b - |p_j(t) - p_j(t0)|, dist(p, AABB_j(t)) - R_max)
//!   L = min of these. Moving objects only translate, so |p_j(t) - p_j(t0)| bounds their motion.
//! Does not allocate in update() beyond what check() does. Not thread-safe.
class GroundTruthMonitor {
 public:
  //! `world` must outlive the monitor. Throws std::invalid_argument for a bad body, cap or
  //! params.
  GroundTruthMonitor(BodyGeometry body, const World& world, double distance_cap_m = 2.0,
                     GroundTruthSkipParams params = {});

  //! Ground truth of the body at T_W_B at the world's current time.
  const GroundTruthStep& update(const Pose& T_W_B);
  //! Starts a new window for the min-clearance tolerance (e.g. each planning cycle): the
  //! window minimum restarts at the cap, and the tolerance refers to it from now on.
  void start_window();

  std::int64_t updates() const { return updates_; }
  std::int64_t exact_checks() const { return exact_checks_; }
  //! Smallest exact clearance since start_window() (the cap if none).
  double window_min_m() const { return window_min_m_; }
  //! Smallest exact clearance since construction (the cap if none).
  double min_m() const { return min_m_; }
  const GroundTruthSkipParams& params() const { return params_; }
  GroundTruthChecker& checker() { return checker_; }

 private:
  double lower_bound(const Pose& T_W_B) const;

  GroundTruthChecker checker_;
  const World* world_;
  GroundTruthSkipParams params_;
  double body_radius_m_;
  GroundTruthStep step_;
  bool have_exact_ = false;
  Pose T0_;                       // pose at the last exact check
  double t0_s_ = 0.0;             // world time at the last exact check
  std::uint64_t revision0_ = 0;   // world structure revision at the last exact check
  std::vector<Vec3> moving0_W_;   // moving objects' positions at the last exact check
  double window_min_m_;
  double min_m_;
  std::int64_t updates_ = 0;
  std::int64_t exact_checks_ = 0;
};

}  // namespace omnidwa::sim
