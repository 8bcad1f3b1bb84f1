// Uses the installed omnidwa::core: a body twist (v_B = 1 m/s forward, yaw rate pi/2 rad/s)
// held for 1 s traces a quarter circle of radius 2/pi. Returns 0 iff integrate_twist agrees
// (and, with omnidwa::experiments, iff the Wilson interval of 5 / 10 is the textbook one).
#include <omnidwa/geometry.hpp>
#ifdef OMNIDWA_CONSUMER_EXPERIMENTS
#include <omnidwa/experiments/statistics.hpp>
#endif

#include <cmath>
#include <cstdio>
#include <numbers>

int main() {
  const double w = std::numbers::pi / 2.0;
  const omnidwa::Twist xi{omnidwa::Vec3(1.0, 0.0, 0.0), omnidwa::Vec3(0.0, 0.0, w)};
  const omnidwa::Pose T = omnidwa::integrate_twist(omnidwa::Pose{}, xi, 1.0);

  const double r = 1.0 / w;
  const omnidwa::Vec3 p_expected(r, r, 0.0);  // (r sin(wt), r (1 - cos(wt)), 0) at wt = pi/2
  const omnidwa::Quat q_expected(Eigen::AngleAxisd(w, omnidwa::Vec3::UnitZ()));
  const double p_err = (T.p_W - p_expected).norm();
  const double q_err = omnidwa::rotation_angle(T.q_W_B, q_expected);
  std::printf("omnidwa consumer: p_W = (%.9f, %.9f, %.9f), position error %.3g m, "
              "rotation error %.3g rad\n", T.p_W.x(), T.p_W.y(), T.p_W.z(), p_err, q_err);
  bool ok = p_err < 1e-9 && q_err < 1e-9;
#ifdef OMNIDWA_CONSUMER_EXPERIMENTS
  // Wilson 95 % interval of 5 successes in 10: [0.2366, 0.7634] (symmetric about 0.5).
  const omnidwa::experiments::Interval wi = omnidwa::experiments::wilson_interval(5, 10);
  std::printf("omnidwa consumer: experiments Wilson interval of 5 / 10 = [%.4f, %.4f]\n", wi.low, wi.high);
  ok = ok && std::abs(wi.low - 0.236593) < 1e-5 && std::abs(wi.low + wi.high - 1.0) < 1e-12;
#endif
  return ok ? 0 : 1;
}
