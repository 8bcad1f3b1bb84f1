#include "omnidwa/sim/faults.hpp"

#include <cmath>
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

Twist fault_tolerant_command(const Twist& command_B, const Quat& q_W_B, const Vec3& up_B, double gain_per_s) {
  const Vec3 u = q_W_B.conjugate() * Vec3::UnitZ();  // world up in B
  Twist c = command_B;
  c.omega_B = command_B.omega_B.dot(u) * u + gain_per_s * up_B.cross(u);
  return c;
}

}  // namespace omnidwa::sim
