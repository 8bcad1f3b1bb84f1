#include "omnidwa/sim/faults.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "omnidwa/sim/scenario_settings.hpp"

namespace omnidwa::sim {
namespace {

constexpr double kDeg = kPi / 180.0;

// splitmix64: independent seeds for the fault streams from one trial seed.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) { return mix(mix(seed ^ 0xFA0175ull) + stream); }

}  // namespace

bool OdometryFaultSpec::active() const {
  return position_noise_m > 0.0 || attitude_noise_deg > 0.0 || velocity_noise_mps > 0.0 || !position_bias_m.isZero(0.0) ||
         !attitude_bias_deg.isZero(0.0) || !velocity_bias_mps.isZero(0.0) || dropout_probability > 0.0;
}

bool FaultSpec::active() const {
  return odometry.active() || camera.active() || latency.active() || gusts.active() || rotor.active();
}

std::vector<std::string> FaultSpec::validate() const { return config::range_problems(*this, "faults"); }

FaultInjector::FaultInjector(const FaultSpec& spec, std::uint64_t trial_seed)
    : spec_(spec),
      odometry_rng_(stream_seed(trial_seed, 1)),
      dropout_rng_(stream_seed(trial_seed, 2)),
      frame_rng_(stream_seed(trial_seed, 3)),
      latency_rng_(stream_seed(trial_seed, 4)),
      gust_rng_(stream_seed(trial_seed, 5)) {
  if (spec_.gusts.active()) next_gust_s_ = std::exponential_distribution<double>(spec_.gusts.rate_hz)(gust_rng_);
}

bool FaultInjector::odometry(double t_s, const VehicleState& truth, VehicleState& out) {
  const OdometryFaultSpec& o = spec_.odometry;
  if (o.dropout_probability > 0.0) {
    if (t_s < dropout_until_s_) return false;
    if (std::uniform_real_distribution<double>(0.0, 1.0)(dropout_rng_) < o.dropout_probability) {
      dropout_until_s_ = t_s + o.dropout_duration_s;
      return false;
    }
  }
  out = truth;
  std::normal_distribution<double> n01(0.0, 1.0);
  auto gauss3 = [&](double sd) {
    if (!(sd > 0.0)) return Vec3(Vec3::Zero());
    const double x = n01(odometry_rng_), y = n01(odometry_rng_), z = n01(odometry_rng_);
    return Vec3(sd * Vec3(x, y, z));
  };
  out.T_W_B.p_W += o.position_bias_m + gauss3(o.position_noise_m);
  const Vec3 phi_B = kDeg * o.attitude_bias_deg + gauss3(o.attitude_noise_deg * kDeg);
  if (!phi_B.isZero(0.0)) out.T_W_B.q_W_B = (out.T_W_B.q_W_B * so3_exp(phi_B)).normalized();
  out.twist_B.v_B += o.velocity_bias_mps + gauss3(o.velocity_noise_mps);
  return true;
}

bool FaultInjector::drop_frame() {
  if (!(spec_.camera.drop_fraction > 0.0)) return false;
  return std::uniform_real_distribution<double>(0.0, 1.0)(frame_rng_) < spec_.camera.drop_fraction;
}

double FaultInjector::latency_spike_s() {
  if (!spec_.latency.active()) return 0.0;
  return std::uniform_real_distribution<double>(0.0, 1.0)(latency_rng_) < spec_.latency.spike_probability ? spec_.latency.spike_s
                                                                                                          : 0.0;
}

Disturbance FaultInjector::disturbance(double t_s) {
  Disturbance d;
  wind_W_ = Vec3::Zero();
  const GustFaultSpec& g = spec_.gusts;
  if (!g.active()) return d;
  if (gust_start_s_ >= 0.0 && t_s >= gust_start_s_ + g.duration_s) {  // the gust is over: draw the next onset
    next_gust_s_ = gust_start_s_ + g.duration_s + std::exponential_distribution<double>(g.rate_hz)(gust_rng_);
    gust_start_s_ = -1.0;
  }
  if (gust_start_s_ < 0.0 && t_s >= next_gust_s_) {
    gust_start_s_ = next_gust_s_;
    const double a = std::uniform_real_distribution<double>(0.0, 2.0 * kPi)(gust_rng_);
    gust_dir_W_ = Vec3(std::cos(a), std::sin(a), 0.0);
  }
  if (gust_start_s_ < 0.0) return d;
  const double phase = (t_s - gust_start_s_) / g.duration_s;  // in [0, 1)
  const double speed = 0.5 * g.speed_mps * (1.0 - std::cos(2.0 * kPi * phase));
  wind_W_ = speed * gust_dir_W_;
  d.wind_W = wind_W_;
  d.force_W = g.drag_N_per_mps2 * speed * wind_W_;
  return d;
}

Vec3 fault_tolerant_up_B(const ThrustAllocator& allocator, double mass_kg, double gravity_mps2, double hover_margin) {
  const double weight_N = mass_kg * gravity_mps2;
  std::vector<double> f(static_cast<std::size_t>(allocator.rotor_count()));
  auto hovers = [&](const Vec3& up_B) {
    Wrench w;
    w.force_B = hover_margin * weight_N * up_B;
    return !allocator.allocate(w, f).saturated;
  };
  if (hovers(Vec3::UnitZ())) return Vec3::UnitZ();
  for (int tilt = 2; tilt <= 90; tilt += 2) {  // the first ring with a hover: smallest tilt
    const double th = tilt * kDeg;
    for (int az = 0; az < 360; az += 2) {
      const double a = az * kDeg;
      const Vec3 up(std::sin(th) * std::cos(a), std::sin(th) * std::sin(a), std::cos(th));
      if (hovers(up)) return up;
    }
  }
  return Vec3::UnitZ();
}

namespace {

// The correction turning world up (u, in B) onto up_B: gain (up_B x u), its norm limited to
// max_rate when max_rate > 0 (then also well defined at 180 deg).
Vec3 tilt_correction(const Vec3& u, const Vec3& up_B, double gain_per_s, double max_rate_radps) {
  const Vec3 c = up_B.cross(u);
  if (!(max_rate_radps > 0.0)) return gain_per_s * c;
  const double s = c.norm();
  const double angle = std::atan2(s, up_B.dot(u));
  Vec3 axis;
  if (s > 1e-9) axis = c / s;
  else if (angle < 1.0) return Vec3::Zero();  // there
  else axis = up_B.unitOrthogonal();          // opposite: any axis at right angles
  return std::min(max_rate_radps, gain_per_s * angle) * axis;
}

// The zonotope {A f : 0 <= f <= f_max} of the usable rotors in coordinates (F, tau / arm):
// its facet normals (unit) and support values h(n) = sum_i max(0, n . g_i).
struct Facet {
  Vec6 n;
  double h;
};
std::vector<Facet> zonotope_facets(const ThrustAllocator& allocator, double torque_arm_m) {
  std::vector<Vec6> g;
  for (int i = 0; i < allocator.rotor_count(); ++i) {
    if (allocator.rotor_disabled(i)) continue;
    Vec6 c = allocator.matrix().col(i) * allocator.max_thrust_N(i);
    c.tail<3>() /= torque_arm_m;
    g.push_back(c);
  }
  std::vector<Facet> facets;
  const int m = static_cast<int>(g.size());
  if (m < 6) return facets;
  std::vector<int> pick{0, 1, 2, 3, 4};
  Eigen::Matrix<double, 6, 5> M;
  for (;;) {  // every 5-subset of the generators that spans a hyperplane
    for (int k = 0; k < 5; ++k) M.col(k) = g[static_cast<std::size_t>(pick[static_cast<std::size_t>(k)])];
    const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 5>> svd(M, Eigen::ComputeFullU);
    const auto& sv = svd.singularValues();
    if (sv(4) > 1e-9 * sv(0)) {
      const Vec6 n = svd.matrixU().col(5);
      for (double sign : {1.0, -1.0}) {
        Facet f{sign * n, 0.0};
        for (const Vec6& gi : g) f.h += std::max(0.0, f.n.dot(gi));
        facets.push_back(f);
      }
    }
    int k = 4;
    while (k >= 0 && pick[static_cast<std::size_t>(k)] == m - 5 + k) --k;
    if (k < 0) break;
    ++pick[static_cast<std::size_t>(k)];
    for (int j = k + 1; j < 5; ++j) pick[static_cast<std::size_t>(j)] = pick[static_cast<std::size_t>(j - 1)] + 1;
  }
  return facets;
}

double margin_of(const std::vector<Facet>& facets, const Vec6& y) {
  if (facets.empty()) return -std::numeric_limits<double>::infinity();
  double m = std::numeric_limits<double>::infinity();
  for (const Facet& f : facets) m = std::min(m, f.h - f.n.dot(y));
  return m;
}

}  // namespace

double wrench_margin(const ThrustAllocator& allocator, const Wrench& w, double torque_arm_m) {
  Vec6 y = w.to_vector();
  y.tail<3>() /= torque_arm_m;
  return margin_of(zonotope_facets(allocator, torque_arm_m), y);
}

namespace {
template <class Allowed>
bool search_max_margin(const std::vector<Facet>& facets, double weight_N, const Allowed& allowed, Vec3& best) {
  best = Vec3::UnitZ();
  double best_margin = -std::numeric_limits<double>::infinity();
  bool found = false;
  for (int tilt = 0; tilt <= 180; tilt += 2) {
    const double th = tilt * kDeg;
    for (int az = 0; az < 360; az += 2) {
      const double a = az * kDeg;
      const Vec3 up(std::sin(th) * std::cos(a), std::sin(th) * std::sin(a), std::cos(th));
      if (allowed(up)) {
        Vec6 y = Vec6::Zero();
        y.head<3>() = weight_N * up;
        const double m = margin_of(facets, y);
        if (m > best_margin) best_margin = m, best = up, found = true;
      }
      if (tilt == 0 || tilt == 180) break;  // the poles: one direction
    }
  }
  if (!found) return false;
  // Refined around it: +-2 deg in 0.1 deg steps along two directions at right angles.
  const Vec3 e1 = best.unitOrthogonal(), e2 = best.cross(e1);
  const Vec3 coarse = best;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      const Vec3 up = (coarse + std::tan(0.1 * i * kDeg) * e1 + std::tan(0.1 * j * kDeg) * e2).normalized();
      if (!allowed(up)) continue;
      Vec6 y = Vec6::Zero();
      y.head<3>() = weight_N * up;
      const double m = margin_of(facets, y);
      if (m > best_margin) best_margin = m, best = up;
    }
  return true;
}
}  // namespace

Vec3 max_margin_up_B(const ThrustAllocator& allocator, double mass_kg, double gravity_mps2, double torque_arm_m,
                     const Vec3* camera_axis_B, double camera_elevation_max_rad) {
  if (camera_axis_B) {  // constrained first; nothing allowed: unconstrained
    const Vec3 c = camera_axis_B->normalized();
    const double limit = std::sin(std::clamp(camera_elevation_max_rad, 0.0, kPi / 2));
    const auto allowed = [&](const Vec3& up) { return std::abs(up.dot(c)) <= limit; };
    const std::vector<Facet> facets = zonotope_facets(allocator, torque_arm_m);
    Vec3 best;
    if (search_max_margin(facets, mass_kg * gravity_mps2, allowed, best)) return best;
  }
  Vec3 best;
  search_max_margin(zonotope_facets(allocator, torque_arm_m), mass_kg * gravity_mps2, [](const Vec3&) { return true; }, best);
  return best;
}

Twist fault_tolerant_command(const Twist& command_B, const Quat& q_W_B, const Vec3& up_B, double gain_per_s,
                             double max_rate_radps) {
  const Vec3 u = q_W_B.conjugate() * Vec3::UnitZ();  // world up in B
  Twist c = command_B;
  c.omega_B = command_B.omega_B.dot(u) * u + tilt_correction(u, up_B, gain_per_s, max_rate_radps);
  return c;
}

Quat fault_tolerant_frame(const Vec3& up_B) {
  const Vec3 z = up_B.normalized();
  Vec3 x = Vec3::UnitX() - Vec3::UnitX().dot(z) * z;
  if (x.norm() < 1e-6) x = Vec3::UnitY() - Vec3::UnitY().dot(z) * z;
  x.normalize();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return Quat(R).normalized();
}

GlobalPath reexpress_path(const GlobalPath& path, const Vec3& up_B) {
  const Quat q_N_B = fault_tolerant_frame(up_B).conjugate();
  std::vector<Waypoint> w = path.waypoints();
  for (Waypoint& p : w) p.q_W_B = (p.q_W_B * q_N_B).normalized();
  return GlobalPath(std::move(w));
}

RotorFaultResponse::RotorFaultResponse(const RotorFaultSpec& spec, const Vec3& up_B, const RigidBodyState& at_loss)
    : spec_(spec), up_B_(up_B.normalized()), z_hold_m_(at_loss.T_W_B.p_W.z()), settled_(!spec.hold_while_turning) {}

std::optional<RotorFaultResponse> RotorFaultResponse::engage(VehicleSimulator& vehicle, const RotorFaultSpec& rf,
                                                             const Vec3* camera_axis_B) {
  if (!rf.detected || rf.attitude == FaultTolerantAttitude::None) return std::nullopt;
  const auto* rotors = dynamic_cast<const RotorActuator*>(&vehicle.actuator());
  if (!rotors) return std::nullopt;
  const double m = vehicle.params().body.mass_kg, g = vehicle.params().body.gravity_mps2;
  const Vec3 up_B = rf.attitude == FaultTolerantAttitude::MaxMargin
                        ? max_margin_up_B(rotors->allocator(), m, g, 0.45, camera_axis_B, rf.camera_elevation_max_deg * kDeg)
                        : fault_tolerant_up_B(rotors->allocator(), m, g);
  vehicle.set_vertical_priority(rf.vertical_priority, rf.torque_priority);
  ControllerParams cp = vehicle.params().controller;
  if (rf.turn_accel_radps2 > 0.0) cp.max_angular_accel_radps2 = rf.turn_accel_radps2;
  if (rf.turn_rate_gain_per_s > 0.0) cp.kp_angular_per_s = Vec3::Constant(rf.turn_rate_gain_per_s);
  vehicle.set_controller_params(cp);
  return RotorFaultResponse(rf, up_B, vehicle.state());
}

Twist RotorFaultResponse::command(const Twist& planner_B, const RigidBodyState& s) {
  const Quat q = s.T_W_B.q_W_B.normalized();
  const Vec3 u = q.conjugate() * Vec3::UnitZ();
  const double max_rate = spec_.turn_rate_deg_s * kDeg;
  if (!settled_) {
    const double angle = std::atan2(up_B_.cross(u).norm(), up_B_.dot(u));
    const Vec3 tilt_rate = s.omega_B - s.omega_B.dot(u) * u;
    if (angle <= spec_.settle_deg * kDeg && tilt_rate.norm() < kSettleRate_radps) settled_ = true;
  }
  if (settled_) return fault_tolerant_command(planner_B, q, up_B_, kTurnGain_per_s, max_rate);
  // Turning: a hover that climbs back to the loss height (never down), no yaw.
  const double vz = std::clamp(kHoldGain_per_s * (z_hold_m_ - s.T_W_B.p_W.z()), 0.0, kMaxClimb_mps);
  Twist c;
  c.v_B = q.conjugate() * Vec3(0.0, 0.0, vz);
  c.omega_B = tilt_correction(u, up_B_, kTurnGain_per_s, max_rate);
  return c;
}

}  // namespace omnidwa::sim
