#pragma once
// Moving-obstacle evasion (paper section II-D): threat message -> closest point of approach
// (CPA) with latency compensation -> risk test -> candidate evasion directions -> forward-
// simulated manoeuvre per candidate, checked with the planner's sphere model (eq. 1) against
// the static map and the unknown obstacles -> the first collision-free candidate.
//
// Sign conventions: r = p_obs - p_vehicle (from the vehicle to the obstacle) and
// v_rel = v_obs - v_vehicle, so r + v_rel t is the obstacle's position relative to the
// vehicle at time t. All vectors are in the world frame W.
//   t_cpa  = -(r . v_rel) / |v_rel|^2      (0 when |v_rel| < min_relative_speed_mps)
//   d_miss = |r + v_rel t_cpa|             (eq. 10, eq:d_miss)
//   risk  <=> 0 <= t_cpa <= t_cpa_threshold_s  and  d_miss < r_bounding + r_obstacle + margin
// (eq. 11; the threshold on t_cpa is the paper's "premature evasion is avoided").
//
// Candidate directions (eq. 12 and the rotation set E):
//   e_opt = (v_msg x r) / |v_msg x r|.
//   Degenerate cases: if |v_msg| < min_speed_mps the rotation axis is r^ instead of v_msg^
//   (or world +z if |r| is also ~0); if the axis and r are parallel (|a^ x r^| <
//   parallel_sin_tolerance, head-on) or v_msg ~ 0, e_opt is the unit vector perpendicular to
//   the axis closest to world +z (climb), i.e. normalise(z - (z.a)a); if the axis is within
//   1e-3 rad of vertical, the one closest to world +x.
//   Candidate k is e_opt rotated about the axis (right-hand rule) by angle_k, in the order
//   0, +step, -step, +2 step, -2 step, ... ; the count is floor(2 pi / step) (8 for 45 deg),
//   and +pi appears once (never -pi). For the paper's formula, +90 deg is -r_perp^: AWAY
//   from the obstacle's line of motion; negative angles turn toward it.
//
// Manoeuvre model (per candidate e): orientation held at its current value; world velocity
// ramps linearly from the current velocity v0 to v_target = s e with s = min(evasion_speed,
// largest speed along e within the body-frame per-axis velocity limits); the ramp has
// constant acceleration along (v_target - v0) at the largest magnitude that keeps every
// body-axis component within the linear acceleration limits; then constant v_target.
// Sampled every sample_dt_s over (0, evasion_duration_s] (t = 0 is the current pose and is
// not checked, as in the rollouts); each pose is checked with CollisionChecker::pose_collides.
// The vehicle's current angular velocity is not modelled (the command has omega = 0).
//
// Abort policy: when every candidate is blocked the plan is Aborted; the recommended
// reaction (what Supervisor does) is to brake with the dynamic-window braking command that
// step and re-evaluate on the next.
#include <array>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "omnidwa/collision.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa {

using Mat6 = Eigen::Matrix<double, 6, 6>;

//! A threat as sent by perception: position and velocity at stamp_s (world frame), a size
//! estimate and the [p, v] covariance (diagnostic; not used by the risk test).
//! Bounds of a valid threat message (beyond them its volume and CPA arithmetic overflow).
inline constexpr double kMaxThreatPosition_m = 1e9;
inline constexpr double kMaxThreatSpeed_mps = 1e3;
inline constexpr double kMaxThreatRadius_m = 1e3;

struct ThreatMessage {
  Vec3 p_W = Vec3::Zero();
  Vec3 v_W = Vec3::Zero();
  double stamp_s = 0.0;
  double radius_m = 0.0;  //!< r_obstacle
  Mat6 covariance = Mat6::Zero();
  int id = -1;            //!< track id; the supervisor treats equal ids as the same threat
  //! Every problem, naming the field and value: non-finite fields, radius_m outside
  //! [0, kMaxThreatRadius_m], |p_W| beyond kMaxThreatPosition_m, |v_W| > kMaxThreatSpeed_mps.
  std::vector<std::string> validate() const;
  //! The same test, without allocating.
  bool is_valid() const;
};

//! Which of the collision-free candidates is flown. First: the first in the order 0, +step,
//! -step, ... (the paper: e_opt unless blocked). Farthest: the one whose manoeuvre, braking and
//! stop keep the vehicle farthest from the threat's predicted motion (ties: the first).
enum class EvasionChoice { First, Farthest };

struct EvasionParams {
  double t_cpa_threshold_s = 2.0;        //!< risk only if 0 <= t_cpa <= this
  //! Added to r_bounding + r_obstacle (eq. 10's risk test and the miss distances). Beyond the
  //! paper (which adds none): 0.2 m, so an evasion starts while there is time to move 0.2 m
  //! more; a vehicle that path following turns towards a threat's line is caught earlier.
  double safety_margin_m = 0.2;
  double candidate_step_rad = kPi / 4;  //!< rotation step of the candidates, (0, 2 pi]
  double evasion_speed_mps = 1.0;        //!< speed cap of the manoeuvre
  double evasion_duration_s = 1.0;
  //! Beyond the paper: the manoeuvre lasts until cpa_margin_s past the threat's CPA (at least
  //! evasion_duration_s, at most max_duration_s), so it is checked and flown until the threat
  //! has passed; the supervisor still ends it early once no threat is at risk. false = the
  //! paper's fixed evasion_duration_s (which can end while the threat is still approaching:
  //! the re-planned evasion then starts late, with fewer directions left).
  bool through_cpa = true;
  double cpa_margin_s = 0.5;
  double max_duration_s = 3.0;
  double sample_dt_s = 0.05;             //!< collision-check sampling of the manoeuvre
  //! Beyond the paper: also check the braking that must follow the manoeuvre (decelerating
  //! from its final velocity to rest at the acceleration limits), so that a chosen direction
  //! never ends with the vehicle unable to stop before a wall.
  bool check_braking = true;
  //! Beyond the paper: the braking check first travels this long at the manoeuvre's final
  //! velocity (the planning cycle and command latency before the brake takes effect; 0 = brake
  //! at once, round 1's check).
  double braking_latency_s = 0.0;
  //! Beyond the paper: when every candidate is blocked in full, evade along the candidate
  //! whose longest collision-free prefix (manoeuvre cut short, then its braking) keeps the
  //! vehicle farthest from the threat, if that beats braking in place (EvasionPlan::partial);
  //! false = abort and brake (the paper's "no evasion").
  bool partial_fallback = true;
  EvasionChoice choice = EvasionChoice::Farthest;  //!< beyond the paper: Farthest; the paper: First
  double min_relative_speed_mps = 1e-6;  //!< below: t_cpa = 0
  double min_speed_mps = 1e-6;           //!< |v_msg| below: the threat counts as not moving
  double parallel_sin_tolerance = 1e-6;  //!< sin(angle(axis, r)) below: head-on fallback
  std::vector<std::string> validate() const;
};

struct CpaResult {
  bool valid = false;    //!< false for non-finite input
  double t_cpa_s = 0.0;
  double d_miss_m = 0.0; //!< eq. 10
  bool risk = false;
  Vec3 r_W = Vec3::Zero();      //!< p_obs(now) - p_vehicle
  Vec3 v_rel_W = Vec3::Zero();  //!< v_obs - v_vehicle
  Vec3 p_obs_W = Vec3::Zero();  //!< obstacle position propagated to now
  double latency_s = 0.0;       //!< now - stamp (may be negative for a future stamp)
  double risk_radius_m = 0.0;   //!< r_bounding + r_obstacle + margin
};

//! CPA of one threat against a vehicle at p_vehicle_W moving with v_vehicle_W, at now_s.
//! Latency compensation: the obstacle is moved by (now_s - stamp_s) * v_W first. No
//! allocation, never throws; invalid (non-finite) input gives valid = false, risk = false.
CpaResult compute_cpa(const ThreatMessage& threat, const Vec3& p_vehicle_W, const Vec3& v_vehicle_W,
                      double now_s, const EvasionParams& params, double r_bounding_sphere_m);

//! Rotation axis of the candidate set: v_msg^, or r^ when v_msg ~ 0, or +z (see header).
Vec3 evasion_axis(const Vec3& v_msg_W, const Vec3& r_W, const EvasionParams& params);
//! e_opt (eq. 12) with the documented degenerate-case fallbacks; always a unit vector
//! perpendicular to evasion_axis(). Finite input required.
Vec3 evasion_direction(const Vec3& v_msg_W, const Vec3& r_W, const EvasionParams& params);
//! floor(2 pi / step) (at least 1).
int candidate_count(double step_rad);
//! Angle of candidate k: 0, +step, -step, +2 step, ... (+pi never repeated as -pi).
double candidate_angle(int k, double step_rad);
//! The candidate directions in order into `out` (resized to candidate_count()).
void candidate_directions(const Vec3& e_opt_W, const Vec3& axis_W, double step_rad, std::vector<Vec3>& out);

//! The manoeuvre along one direction (see the header comment), time measured from its start.
struct EvasionManoeuvre {
  Pose start;                      //!< pose at t = 0 (its orientation is held)
  Vec3 v_start_W = Vec3::Zero();
  Vec3 v_target_W = Vec3::Zero();
  double accel_mps2 = 0.0;         //!< magnitude along (v_target - v_start)
  double ramp_time_s = 0.0;
  double duration_s = 0.0;
  std::array<double, 3> velocity_max_B{};  //!< body-frame linear limits (for the command clip)

  //! World velocity at time t (clamped to [0, duration_s]).
  Vec3 velocity_W(double t_s) const;
  //! Pose at time t (clamped to [0, duration_s]).
  Pose pose(double t_s) const;
};

//! Builds the manoeuvre from pose T_W_B with world velocity v0_W along unit e_W.
EvasionManoeuvre make_evasion_manoeuvre(const Pose& T_W_B, const Vec3& v0_W, const Vec3& e_W,
                                        const Limits& limits, const EvasionParams& params);

struct CandidateReport {
  Vec3 direction_W = Vec3::Zero();
  double angle_rad = 0.0;           //!< rotation of e_opt about the axis
  bool collision_free = false;
  int first_colliding_sample = -1;  //!< sample index k (t = (k+1) dt), -1 if free
  bool blocked_by_unknown = false;  //!< the first hit was against O_u (else O_obs)
  //! Not admissible: it would undo the previous evasion (EvasionConstraints::keep_along_W);
  //! not simulated (collision_free false, first_colliding_sample -1).
  bool undoes_previous = false;
  //! Diagnostic: smallest distance between the vehicle's bounding-sphere centre and the
  //! threat (propagated at constant velocity) over the sampled manoeuvre [m].
  double min_threat_distance_m = 0.0;
};

struct EvasionPlan {
  enum class Status { NoThreat, Evade, Aborted, InvalidInput };
  Status status = Status::InvalidInput;
  std::string message;              //!< why, for InvalidInput / Aborted
  CpaResult cpa;
  int threat_id = -1;
  double start_time_s = 0.0;        //!< now_s of plan()
  Vec3 axis_W = Vec3::Zero();       //!< rotation axis of the candidates
  int chosen = -1;                  //!< index into candidates, -1 unless Evade
  std::vector<CandidateReport> candidates;  //!< every candidate evaluated (all when Aborted)
  Vec3 direction_W = Vec3::Zero();  //!< the chosen direction
  double duration_s = 0.0;
  //! Evade with a manoeuvre cut short (EvasionParams::partial_fallback): every candidate was
  //! blocked in full; `message` says how long and why.
  bool partial = false;
  std::vector<Pose> trajectory;     //!< chosen manoeuvre at t_k = (k+1) dt, k = 0..
  EvasionManoeuvre manoeuvre;       //!< chosen manoeuvre (evasion_command reads it)
};
const char* to_string(EvasionPlan::Status s);

//! Extra rules for one plan() (threat memory, issue 13). The defaults change nothing.
struct EvasionConstraints {
  //! Non-zero: a candidate e with e . keep_along_W < -1e-9 |keep_along_W| is not admissible
  //! (a second evasion of the same threat may not undo the first: pass the first's direction).
  Vec3 keep_along_W = Vec3::Zero();
  //! Check the braking after the manoeuvre even when EvasionParams::check_braking is off.
  bool check_braking = false;
};

class EvasionPlanner {
 public:
  //! Invalid vehicle or params are listed by problems(); plan() then returns InvalidInput.
  EvasionPlanner(VehicleModel vehicle, EvasionParams params);

  //! CPA of a threat against the vehicle's bounding-sphere centre (velocity including
  //! omega x offset), radius = un-inflated bounding sphere (the paper's r_bounding-sphere).
  CpaResult cpa(const Pose& T_W_B, const Twist& twist_B, const ThreatMessage& threat, double now_s) const;

  //! Full evasion decision. Never throws. NoThreat when the CPA shows no risk; else the
  //! candidates are tried in order and the first collision-free one is chosen (Evade), or
  //! Aborted when all are blocked. Either map may be null (not checked).
  EvasionPlan plan(const Pose& T_W_B, const Twist& twist_B, const ThreatMessage& threat, double now_s,
                   const DistanceQuery* static_map, const DistanceQuery* unknown) const;
  //! The same into `out`, reusing its buffers (no allocation once they have grown).
  void plan(const Pose& T_W_B, const Twist& twist_B, const ThreatMessage& threat, double now_s,
            const DistanceQuery* static_map, const DistanceQuery* unknown, EvasionPlan& out) const;
  //! The same with constraints (inadmissible candidates are reported, undoes_previous, and
  //! skipped; Aborted when no admissible candidate is free).
  void plan(const Pose& T_W_B, const Twist& twist_B, const ThreatMessage& threat, double now_s,
            const DistanceQuery* static_map, const DistanceQuery* unknown, const EvasionConstraints& constraints,
            EvasionPlan& out) const;

  const VehicleModel& vehicle() const { return vehicle_; }
  const EvasionParams& params() const { return params_; }

 private:
  static constexpr int kMaxTailSamples = 256;
  struct BrakingTail {
    int first_colliding_sample = -1;  //!< -1: free
    Vec3 p_stop_W = Vec3::Zero();     //!< body origin at rest
    double duration_s = 0.0;          //!< latency + braking time
    int samples = 0;                  //!< positions_W filled (the first min(count, kMax))
    std::array<Vec3, kMaxTailSamples> positions_W{};
  };
  BrakingTail braking_tail(const Pose& T_W_B, const Pose& P_end, const Vec3& v_end, const DistanceQuery* static_map,
                           const DistanceQuery* unknown, bool check_static, bool check_unknown) const;
  //! params_ with the manoeuvre's duration for this CPA (through_cpa).
  EvasionParams params_for(const CpaResult& cpa) const;
  bool choose_by_miss(const EvasionParams& params, const Pose& T_W_B, const Twist& twist_B, const ThreatMessage& threat,
                      const DistanceQuery* static_map,
                      const DistanceQuery* unknown, bool partial, EvasionPlan& out) const;

 public:
  const std::vector<std::string>& problems() const { return problems_; }
  double bounding_radius_m() const { return bounding_.radius_m; }

 private:
  VehicleModel vehicle_;
  EvasionParams params_;
  std::vector<std::string> problems_;
  CollisionChecker checker_;
  Sphere bounding_;
};

//! Body twist to command t_since_start_s into the plan's manoeuvre, for a vehicle now at
//! T_W_B: the manoeuvre's world velocity at that time (clamped to [0, duration]) rotated
//! into the current body frame and clipped per axis to the velocity limits; omega = 0.
//! Zero twist unless plan.status == Evade and the input is finite.
Twist evasion_command(const EvasionPlan& plan, const Pose& T_W_B, double t_since_start_s);

}  // namespace omnidwa
