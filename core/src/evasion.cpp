#include "omnidwa/evasion.hpp"
#include "omnidwa/config/reactive_settings.hpp"
#include "omnidwa/validation.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace omnidwa {
namespace {


std::string vec(const Vec3& v) { return format_vec(v); }

constexpr double kTiny = 1e-12;
constexpr double kVerticalSin = 1e-3;  // axis within ~1e-3 rad of vertical: use +x instead of +z

// Unit vector perpendicular to unit `a`, closest to world +z (or +x when a is ~vertical).
Vec3 perpendicular_closest_to_up(const Vec3& a) {
  Vec3 u = Vec3::UnitZ() - a.z() * a;
  if (u.norm() < kVerticalSin) u = Vec3::UnitX() - a.x() * a;
  return u.normalized();
}

}  // namespace

std::vector<std::string> ThreatMessage::validate() const {
  std::vector<std::string> p;
  if (!all_finite(p_W) || p_W.cwiseAbs().maxCoeff() > kMaxThreatPosition_m)
    p.push_back("threat.p_W must be finite and within 1e9 m, got " + vec(p_W));
  if (!all_finite(v_W) || v_W.norm() > kMaxThreatSpeed_mps)
    p.push_back("threat.v_W must be finite with |v| <= 1000 m/s, got " + vec(v_W));
  if (!std::isfinite(stamp_s)) p.push_back("threat.stamp_s must be finite, got " + format_number(stamp_s));
  if (!std::isfinite(radius_m) || radius_m < 0.0)
    p.push_back("threat.radius_m must be finite and >= 0, got " + format_number(radius_m));
  else if (radius_m > kMaxThreatRadius_m)
    p.push_back("threat.radius_m must be <= 1000, got " + format_number(radius_m));
  if (!covariance.allFinite()) p.push_back("threat.covariance must be finite");
  return p;
}

bool ThreatMessage::is_valid() const {
  return all_finite(p_W) && p_W.cwiseAbs().maxCoeff() <= kMaxThreatPosition_m && all_finite(v_W) &&
         v_W.norm() <= kMaxThreatSpeed_mps && std::isfinite(stamp_s) && std::isfinite(radius_m) && radius_m >= 0.0 &&
         radius_m <= kMaxThreatRadius_m && covariance.allFinite();
}

std::vector<std::string> EvasionParams::validate() const {
  std::vector<std::string> p = config::range_problems(*this, "evasion");
  if (std::isfinite(candidate_step_rad) && candidate_step_rad > 2.0 * kPi + 1e-12)
    p.push_back("evasion.candidate_step_deg must be <= 360, got " + format_number(candidate_step_rad / config::kDegToRad));
  if (std::isfinite(evasion_duration_s) && std::isfinite(sample_dt_s) && sample_dt_s > 0.0 &&
      evasion_duration_s / sample_dt_s > 100000.0)
    p.push_back("evasion.evasion_duration_s / sample_dt_s must be <= 100000, got " +
                format_number(evasion_duration_s / sample_dt_s));
  if (std::isfinite(max_duration_s) && std::isfinite(sample_dt_s) && sample_dt_s > 0.0 &&
      max_duration_s / sample_dt_s > 100000.0)
    p.push_back("evasion.max_duration_s / sample_dt_s must be <= 100000, got " + format_number(max_duration_s / sample_dt_s));
  return p;
}


const char* to_string(EvasionPlan::Status s) {
  switch (s) {
    case EvasionPlan::Status::NoThreat: return "no_threat";
    case EvasionPlan::Status::Evade: return "evade";
    case EvasionPlan::Status::Aborted: return "aborted";
    case EvasionPlan::Status::InvalidInput: return "invalid_input";
  }
  return "?";
}

CpaResult compute_cpa(const ThreatMessage& threat, const Vec3& p_vehicle_W, const Vec3& v_vehicle_W, double now_s,
                      const EvasionParams& params, double r_bounding_sphere_m) {
  CpaResult c;
  if (!threat.is_valid() || !all_finite(p_vehicle_W) || !all_finite(v_vehicle_W) || !std::isfinite(now_s) ||
      !std::isfinite(r_bounding_sphere_m))
    return c;
  c.latency_s = now_s - threat.stamp_s;
  c.p_obs_W = threat.p_W + c.latency_s * threat.v_W;  // latency compensation
  c.r_W = c.p_obs_W - p_vehicle_W;
  c.v_rel_W = threat.v_W - v_vehicle_W;
  const double v2 = c.v_rel_W.squaredNorm();
  const double vmin = params.min_relative_speed_mps;
  c.t_cpa_s = (v2 < vmin * vmin) ? 0.0 : -c.r_W.dot(c.v_rel_W) / v2;
  c.d_miss_m = (c.r_W + c.v_rel_W * c.t_cpa_s).norm();  // eq. 10
  c.risk_radius_m = r_bounding_sphere_m + threat.radius_m + params.safety_margin_m;
  c.valid = std::isfinite(c.t_cpa_s) && std::isfinite(c.d_miss_m);
  c.risk = c.valid && c.t_cpa_s >= 0.0 && c.t_cpa_s <= params.t_cpa_threshold_s &&
           c.d_miss_m < c.risk_radius_m;  // eq. 11
  return c;
}

Vec3 evasion_axis(const Vec3& v_msg_W, const Vec3& r_W, const EvasionParams& params) {
  if (v_msg_W.norm() >= params.min_speed_mps) return v_msg_W.normalized();
  if (r_W.norm() > kTiny) return r_W.normalized();
  return Vec3::UnitZ();
}

Vec3 evasion_direction(const Vec3& v_msg_W, const Vec3& r_W, const EvasionParams& params) {
  const Vec3 a = evasion_axis(v_msg_W, r_W, params);
  if (v_msg_W.norm() >= params.min_speed_mps && r_W.norm() > kTiny) {
    const Vec3 c = v_msg_W.cross(r_W);  // eq. 12
    if (c.norm() >= params.parallel_sin_tolerance * v_msg_W.norm() * r_W.norm()) return c.normalized();
  }
  return perpendicular_closest_to_up(a);
}

int candidate_count(double step_rad) {
  if (!(step_rad > 0.0) || !std::isfinite(step_rad)) return 1;
  const double n = std::floor(2.0 * kPi / step_rad + 1e-9);
  return static_cast<int>(std::clamp(n, 1.0, 1e6));
}

double candidate_angle(int k, double step_rad) {
  if (k <= 0) return 0.0;
  const int m = (k + 1) / 2;
  return (k % 2 == 1 ? 1.0 : -1.0) * m * step_rad;
}

void candidate_directions(const Vec3& e_opt_W, const Vec3& axis_W, double step_rad, std::vector<Vec3>& out) {
  const int n = candidate_count(step_rad);
  out.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    out[static_cast<std::size_t>(k)] =
        (Eigen::AngleAxisd(candidate_angle(k, step_rad), axis_W) * e_opt_W).normalized();
}

Vec3 EvasionManoeuvre::velocity_W(double t) const {
  t = std::clamp(t, 0.0, duration_s);
  if (t < ramp_time_s) return v_start_W + (v_target_W - v_start_W) * (t / ramp_time_s);
  return v_target_W;
}

Pose EvasionManoeuvre::pose(double t) const {
  t = std::clamp(t, 0.0, duration_s);
  Pose T = start;
  if (t < ramp_time_s) {
    T.p_W += v_start_W * t + 0.5 * (v_target_W - v_start_W) * (t * t / ramp_time_s);
  } else {
    T.p_W += 0.5 * (v_start_W + v_target_W) * ramp_time_s + v_target_W * (t - ramp_time_s);
  }
  return T;
}

EvasionManoeuvre make_evasion_manoeuvre(const Pose& T_W_B, const Vec3& v0_W, const Vec3& e_W, const Limits& limits,
                                        const EvasionParams& params) {
  EvasionManoeuvre m;
  m.start = T_W_B;
  m.duration_s = params.evasion_duration_s;
  for (int a = 0; a < 3; ++a) m.velocity_max_B[static_cast<std::size_t>(a)] = limits.velocity_max[static_cast<std::size_t>(a)];
  const Mat3 R = T_W_B.q_W_B.toRotationMatrix();
  // Speed along e within the body-frame per-axis velocity box.
  const Vec3 e_B = R.transpose() * e_W;
  double s = params.evasion_speed_mps;
  for (int a = 0; a < 3; ++a)
    if (std::abs(e_B[a]) > kTiny) s = std::min(s, limits.velocity_max[static_cast<std::size_t>(a)] / std::abs(e_B[a]));
  m.v_start_W = v0_W;
  m.v_target_W = s * e_W;
  const Vec3 dv = m.v_target_W - v0_W;
  const double dvn = dv.norm();
  if (dvn > kTiny) {
    // Largest acceleration along dv whose body components stay within the limits.
    const Vec3 d_B = R.transpose() * (dv / dvn);
    double acc = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a)
      if (std::abs(d_B[a]) > kTiny)
        acc = std::min(acc, limits.acceleration_max[static_cast<std::size_t>(a)] / std::abs(d_B[a]));
    m.accel_mps2 = acc;
    m.ramp_time_s = dvn / acc;
  }
  return m;
}

EvasionPlanner::EvasionPlanner(VehicleModel vehicle, EvasionParams params)
    : vehicle_(std::move(vehicle)),
      params_(params),
      problems_(vehicle_.validate()),
      checker_(vehicle_),
      bounding_(vehicle_.bounding_sphere()) {
  for (auto& e : params_.validate()) problems_.push_back(std::move(e));
}

CpaResult EvasionPlanner::cpa(const Pose& T_W_B, const Twist& twist_B, const ThreatMessage& threat,
                              double now_s) const {
  if (!all_finite(T_W_B) || !all_finite(twist_B)) return {};
  const Quat q = T_W_B.q_W_B.normalized();
  const Vec3 c_W = T_W_B.p_W + q * bounding_.center_B;
  const Vec3 v_W = q * (twist_B.v_B + twist_B.omega_B.cross(bounding_.center_B));
  return compute_cpa(threat, c_W, v_W, now_s, params_, bounding_.radius_m);
}

EvasionPlan EvasionPlanner::plan(const Pose& T_W_B, const Twist& twist_B, const ThreatMessage& threat, double now_s,
                                 const DistanceQuery* static_map, const DistanceQuery* unknown) const {
  EvasionPlan out;
  plan(T_W_B, twist_B, threat, now_s, static_map, unknown, out);
  return out;
}

void EvasionPlanner::plan(const Pose& T_W_B, const Twist& twist_B, const ThreatMessage& threat, double now_s,
                          const DistanceQuery* static_map, const DistanceQuery* unknown, EvasionPlan& out) const {
  plan(T_W_B, twist_B, threat, now_s, static_map, unknown, EvasionConstraints{}, out);
}

void EvasionPlanner::plan(const Pose& T_W_B_in, const Twist& twist_B, const ThreatMessage& threat, double now_s,
                          const DistanceQuery* static_map, const DistanceQuery* unknown,
                          const EvasionConstraints& constraints, EvasionPlan& out) const {
  out.status = EvasionPlan::Status::InvalidInput;
  out.message.clear();
  out.cpa = {};
  out.threat_id = threat.id;
  out.start_time_s = now_s;
  out.axis_W = Vec3::Zero();
  out.chosen = -1;
  out.candidates.clear();
  out.direction_W = Vec3::Zero();
  out.duration_s = 0.0;
  out.partial = false;
  out.trajectory.clear();
  out.manoeuvre = {};

  if (!problems_.empty()) {
    out.message = "invalid evasion configuration: " + problems_.front();
    return;
  }
  if (!all_finite(T_W_B_in) || !all_finite(twist_B) || !std::isfinite(now_s)) {
    out.message = "vehicle state or time is not finite";
    return;
  }
  if (std::abs(T_W_B_in.q_W_B.norm() - 1.0) > kQuatNormTolerance) {
    out.message = "vehicle quaternion norm " + format_number(T_W_B_in.q_W_B.norm()) + " is not 1";
    return;
  }
  if (!threat.is_valid()) {
    out.message = "invalid threat message: " + threat.validate().front();
    return;
  }
  Pose T_W_B = T_W_B_in;
  T_W_B.q_W_B.normalize();

  out.cpa = cpa(T_W_B, twist_B, threat, now_s);
  if (!out.cpa.risk) {
    out.status = EvasionPlan::Status::NoThreat;
    return;
  }

  const EvasionParams params = params_for(out.cpa);
  out.axis_W = evasion_axis(threat.v_W, out.cpa.r_W, params);
  const Vec3 e_opt = evasion_direction(threat.v_W, out.cpa.r_W, params);
  const int n = candidate_count(params.candidate_step_rad);
  const double dt = params.sample_dt_s;
  const double T = params.evasion_duration_s;
  const int samples = std::max(1, static_cast<int>(std::ceil(T / dt - 1e-9)));
  const Vec3 v0_W = T_W_B.q_W_B * twist_B.v_B;
  const bool check_static = static_map && static_map->size() > 0;
  const bool check_unknown = unknown && unknown->size() > 0;
  out.candidates.reserve(static_cast<std::size_t>(n));
  const double keep_n = constraints.keep_along_W.norm();
  const bool keep = keep_n > 0.0 && std::isfinite(keep_n);
  const bool check_braking = params.check_braking || constraints.check_braking;
  int undoing = 0;
  bool any_free = false;

  for (int k = 0; k < n; ++k) {
    const double angle = candidate_angle(k, params_.candidate_step_rad);
    CandidateReport rep;
    rep.angle_rad = angle;
    rep.direction_W = (Eigen::AngleAxisd(angle, out.axis_W) * e_opt).normalized();
    if (keep && rep.direction_W.dot(constraints.keep_along_W) < -1e-9 * keep_n) {
      rep.undoes_previous = true;
      ++undoing;
      out.candidates.push_back(rep);
      continue;
    }
    const EvasionManoeuvre m = make_evasion_manoeuvre(T_W_B, v0_W, rep.direction_W, vehicle_.limits, params);
    double min_d2 = squared_distance(T_W_B.transform(bounding_.center_B), out.cpa.p_obs_W);
    for (int j = 0; j < samples; ++j) {
      const double t = std::min((j + 1) * dt, T);
      const Pose P = m.pose(t);
      min_d2 = std::min(min_d2, squared_distance(P.transform(bounding_.center_B), out.cpa.p_obs_W + threat.v_W * t));
      if (rep.first_colliding_sample >= 0) continue;
      if (check_static && checker_.pose_collides(P, *static_map)) {  // eq. 1 vs O_obs
        rep.first_colliding_sample = j;
      } else if (check_unknown && checker_.pose_collides(P, *unknown)) {  // eq. 1 vs O_u
        rep.first_colliding_sample = j;
        rep.blocked_by_unknown = true;
      }
    }
    if (check_braking && rep.first_colliding_sample < 0) {
      const BrakingTail tail = braking_tail(T_W_B, m.pose(T), m.v_target_W, static_map, unknown, check_static, check_unknown);
      if (tail.first_colliding_sample >= 0) rep.first_colliding_sample = samples + tail.first_colliding_sample;
    }
    rep.min_threat_distance_m = std::sqrt(min_d2);
    rep.collision_free = rep.first_colliding_sample < 0;
    out.candidates.push_back(rep);
    if (rep.collision_free && params.choice == EvasionChoice::Farthest) {
      any_free = true;
      continue;  // every candidate is simulated; choose_by_miss picks below
    }
    if (rep.collision_free) {
      out.status = EvasionPlan::Status::Evade;
      out.chosen = k;
      out.direction_W = rep.direction_W;
      out.duration_s = T;
      out.manoeuvre = m;
      out.trajectory.resize(static_cast<std::size_t>(samples));
      for (int j = 0; j < samples; ++j) out.trajectory[static_cast<std::size_t>(j)] = m.pose(std::min((j + 1) * dt, T));
      return;
    }
  }
  if (any_free && choose_by_miss(params, T_W_B, twist_B, threat, static_map, unknown, false, out)) return;
  if (params.partial_fallback && choose_by_miss(params, T_W_B, twist_B, threat, static_map, unknown, true, out)) return;
  out.status = EvasionPlan::Status::Aborted;
  out.message = "all " + std::to_string(n) + " candidates blocked";
  if (undoing > 0) out.message += " (" + std::to_string(undoing) + " would undo the previous evasion)";
}

EvasionPlanner::BrakingTail EvasionPlanner::braking_tail(const Pose& T_W_B, const Pose& P_end, const Vec3& v_end,
                                                       const DistanceQuery* static_map, const DistanceQuery* unknown,
                                                       bool check_static, bool check_unknown) const {
  // From P_end with world velocity v_end: braking_latency_s at v_end, then decelerate along -v
  // at the largest rate the body-frame limits allow, to rest; sampled every sample_dt_s.
  BrakingTail tail;
  tail.p_stop_W = P_end.p_W;
  const double speed = v_end.norm();
  if (!(speed > kTiny)) return tail;
  const double dt = params_.sample_dt_s;
  const Vec3 d_B = T_W_B.q_W_B.conjugate() * (v_end / speed);
  double acc = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
    if (std::abs(d_B[a]) > kTiny) acc = std::min(acc, vehicle_.limits.acceleration_max[static_cast<std::size_t>(a)] / std::abs(d_B[a]));
  const double t_b = speed / acc;
  const double t_l = params_.braking_latency_s;  // at v_end first, then braking
  tail.duration_s = t_l + t_b;
  tail.p_stop_W = P_end.p_W + v_end * tail.duration_s - 0.5 * acc * (v_end / speed) * t_b * t_b;
  const int nb = std::max(1, static_cast<int>(std::ceil((t_l + t_b) / dt - 1e-9)));
  for (int j = 0; j < nb; ++j) {
    const double tau = std::min((j + 1) * dt, t_l + t_b);
    const double tb = std::max(0.0, tau - t_l);
    Pose P = P_end;
    P.p_W += v_end * tau - 0.5 * acc * (v_end / speed) * tb * tb;
    tail.positions_W[static_cast<std::size_t>(std::min(j, kMaxTailSamples - 1))] = P.p_W;
    tail.samples = std::min(j + 1, kMaxTailSamples);
    if ((check_static && checker_.pose_collides(P, *static_map)) || (check_unknown && checker_.pose_collides(P, *unknown))) {
      tail.first_colliding_sample = j;
      return tail;
    }
  }
  return tail;
}

EvasionParams EvasionPlanner::params_for(const CpaResult& cpa) const {
  EvasionParams p = params_;
  if (p.through_cpa && std::isfinite(cpa.t_cpa_s))
    p.evasion_duration_s = std::max(p.evasion_duration_s, std::min(cpa.t_cpa_s + p.cpa_margin_s, p.max_duration_s));
  return p;
}

bool EvasionPlanner::choose_by_miss(const EvasionParams& params, const Pose& T_W_B, const Twist& twist_B,
                                    const ThreatMessage& threat,
                                    const DistanceQuery* static_map, const DistanceQuery* unknown, bool partial,
                                    EvasionPlan& out) const {
  // Miss distance of a manoeuvre: the smallest distance between the bounding-sphere centre and
  // the threat (propagated at constant velocity) over the manoeuvre's samples and its braking,
  // and after the stop the threat's closest approach to the stopping point.
  // partial = false (EvasionChoice::Farthest): among the candidates free in full, the one with
  // the largest miss distance. partial = true (partial_fallback; every admissible candidate is
  // blocked in full): for each candidate the longest prefix T' = j dt whose poses and braking
  // (from the prefix's end velocity) are free; the largest miss distance wins, if it beats
  // braking where the vehicle is.
  const double dt = params.sample_dt_s;
  const double T = params.evasion_duration_s;
  const int samples = std::max(1, static_cast<int>(std::ceil(T / dt - 1e-9)));
  const bool check_static = static_map && static_map->size() > 0;
  const bool check_unknown = unknown && unknown->size() > 0;
  const Vec3 v0_W = T_W_B.q_W_B * twist_B.v_B;
  const Vec3 c_B = bounding_.center_B;
  const Vec3 p_obs = out.cpa.p_obs_W;
  // Smallest distance from the threat (at p_obs + v t) to a vehicle that is at q from time t0 on.
  auto after_stop = [&](const Vec3& q, double t0) {
    const Vec3 r0 = p_obs + threat.v_W * t0 - q;
    const double vv = threat.v_W.squaredNorm();
    const double t = vv > kTiny ? std::max(0.0, -r0.dot(threat.v_W) / vv) : 0.0;
    return (r0 + threat.v_W * t).norm();
  };
  // Miss distance of "manoeuvre up to T', then brake": samples of both phases, then the stop.
  auto miss = [&](const EvasionManoeuvre& m, int j, const BrakingTail& tail) {
    double d = (T_W_B.transform(c_B) - p_obs).norm();
    for (int i = 0; i < j; ++i) {
      const double t = (i + 1) * dt;
      d = std::min(d, (m.pose(t).transform(c_B) - (p_obs + threat.v_W * t)).norm());
    }
    const double t_end = j * dt;
    const Vec3 offset = T_W_B.q_W_B * c_B;
    for (int i = 0; i < tail.samples; ++i) {
      const double t = t_end + std::min((i + 1) * dt, tail.duration_s);
      d = std::min(d, (tail.positions_W[static_cast<std::size_t>(i)] + offset - (p_obs + threat.v_W * t)).norm());
    }
    return std::min(d, after_stop(tail.p_stop_W + offset, t_end + tail.duration_s));
  };
  // Braking where the vehicle is (j = 0): the reference a partial evasion must beat.
  const EvasionManoeuvre still = make_evasion_manoeuvre(T_W_B, v0_W, Vec3::UnitX(), vehicle_.limits, params);
  const BrakingTail stop_now = braking_tail(T_W_B, T_W_B, v0_W, static_map, unknown, check_static, check_unknown);
  const double d_stop = miss(still, 0, stop_now);
  int best_k = -1, best_j = 0;
  double best_d = partial ? d_stop : -1.0;
  for (std::size_t k = 0; k < out.candidates.size(); ++k) {
    const CandidateReport& rep = out.candidates[k];
    if (rep.undoes_previous) continue;
    if (!partial && !rep.collision_free) continue;
    const EvasionManoeuvre m = make_evasion_manoeuvre(T_W_B, v0_W, rep.direction_W, vehicle_.limits, params);
    const int free_poses = rep.first_colliding_sample < 0 ? samples : std::min(samples, rep.first_colliding_sample);
    for (int j = free_poses; j >= (partial ? 1 : samples); --j) {
      const double Tp = std::min(j * dt, T);
      const BrakingTail tail = braking_tail(T_W_B, m.pose(Tp), m.velocity_W(Tp), static_map, unknown, check_static, check_unknown);
      if (partial && tail.first_colliding_sample >= 0) continue;  // (in full, free was checked with braking if asked)
      const double d = miss(m, j, tail);
      if (d > best_d + 1e-9) {
        best_d = d;
        best_k = static_cast<int>(k);
        best_j = j;
      }
      break;  // the longest free prefix of this candidate
    }
  }
  if (best_k < 0) return false;
  const CandidateReport& rep = out.candidates[static_cast<std::size_t>(best_k)];
  out.status = EvasionPlan::Status::Evade;
  out.partial = partial;
  out.chosen = best_k;
  out.direction_W = rep.direction_W;
  out.manoeuvre = make_evasion_manoeuvre(T_W_B, v0_W, rep.direction_W, vehicle_.limits, params);
  out.manoeuvre.duration_s = std::min(best_j * dt, T);
  out.duration_s = out.manoeuvre.duration_s;
  out.trajectory.resize(static_cast<std::size_t>(best_j));
  for (int j = 0; j < best_j; ++j) out.trajectory[static_cast<std::size_t>(j)] = out.manoeuvre.pose(std::min((j + 1) * dt, T));
  if (!partial) {
    out.message = "farthest of the free candidates: " + format_number(best_d) + " m from the threat";
    return true;
  }
  out.message = "partial evasion: every candidate blocked in full; " + format_number(out.duration_s) +
                " s along candidate " + std::to_string(best_k) + " then braking keeps " + format_number(best_d) +
                " m from the threat (braking here: " + format_number(d_stop) + " m)";
  return true;
}

Twist evasion_command(const EvasionPlan& plan, const Pose& T_W_B, double t_since_start_s) {
  Twist cmd;
  if (plan.status != EvasionPlan::Status::Evade || !all_finite(T_W_B) || !std::isfinite(t_since_start_s) ||
      !(T_W_B.q_W_B.norm() > 0.5))
    return cmd;
  const Vec3 v_W = plan.manoeuvre.velocity_W(t_since_start_s);
  Vec3 v_B = T_W_B.q_W_B.normalized().conjugate() * v_W;
  for (int a = 0; a < 3; ++a) {
    const double vmax = plan.manoeuvre.velocity_max_B[static_cast<std::size_t>(a)];
    v_B[a] = std::clamp(v_B[a], -vmax, vmax);
  }
  cmd.v_B = v_B;
  return cmd;
}

}  // namespace omnidwa
