#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <random>

#include "omnidwa/io/vehicle_io.hpp"
#include "omnidwa/sim/actuators.hpp"

namespace omnidwa::sim {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

constexpr double kMass = 3.0, kG = 9.81;

Quat random_attitude(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}

// Optimality certificate for min ||A f - w||^2 + eps ||f||^2 on the box (independent of the
// solver): with g = A^T (A f - w) + eps f, a free rotor has g_i = 0, one at 0 has g_i >= 0,
// one at max has g_i <= 0.
void expect_kkt(const ThrustAllocator& a, const Wrench& w, std::span<const double> f, double eps) {
  Eigen::VectorXd x(a.rotor_count());
  for (int i = 0; i < a.rotor_count(); ++i) x(i) = f[static_cast<std::size_t>(i)];
  const Eigen::VectorXd g = a.matrix().transpose() * (a.matrix() * x - w.to_vector()) + eps * x;
  const double tol = 1e-9 * (1.0 + w.to_vector().norm());
  for (int i = 0; i < a.rotor_count(); ++i) {
    const double hi = a.max_thrust_N(i);
    ASSERT_GE(x(i), 0.0);
    ASSERT_LE(x(i), hi);
    if (x(i) <= 0.0) EXPECT_GE(g(i), -tol) << "rotor " << i;
    else if (x(i) >= hi) EXPECT_LE(g(i), tol) << "rotor " << i;
    else EXPECT_NEAR(g(i), 0.0, tol) << "rotor " << i;
  }
}

TEST(Rotors, DefaultLayoutMatchesThePlannersSphereModel) {
  // Rotor centres = the first eight sphere centres of vehicles/omnicopter.yaml, exactly.
  const auto rotors = omnicopter_rotors();
  const VehicleModel model = io::load_vehicle(OMNIDWA_SOURCE_DIR "/vehicles/omnicopter.yaml");
  ASSERT_EQ(rotors.size(), 8u);
  ASSERT_GE(model.spheres.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_LT((rotors[k].position_B - model.spheres[k].center_B).norm(), 1e-15) << "rotor " << k;
    EXPECT_NEAR(rotors[k].position_B.norm(), 0.45, 1e-15);
    EXPECT_NEAR(rotors[k].thrust_dir_B.norm(), 1.0, 1e-15);
    // 54.7356 deg = acos(1/sqrt 3) from body z; horizontal part tangential (no radial part).
    EXPECT_NEAR(std::abs(rotors[k].thrust_dir_B.z()), 1.0 / std::sqrt(3.0), 1e-15);
    EXPECT_NEAR(rotors[k].thrust_dir_B.dot(Vec3(rotors[k].position_B.x(), rotors[k].position_B.y(), 0)), 0.0, 1e-15);
    EXPECT_EQ(rotors[k].max_thrust_N, 37.0);
    EXPECT_EQ(rotors[k].time_constant_s, 0.03);
    EXPECT_EQ(std::abs(rotors[k].torque_coeff_m), 0.016);
    if (k > 0) {
      EXPECT_EQ(rotors[k].torque_coeff_m, -rotors[k - 1].torque_coeff_m);  // alternating spin
    }
  }
  EXPECT_TRUE(validate_rotors(rotors).empty());
}

TEST(Rotors, AllocationMatrixHasFullRankAndIsotropicForce) {
  const AllocationMatrix A = allocation_matrix(omnicopter_rotors());
  const Eigen::MatrixXd Ad = A;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ad);
  const Eigen::VectorXd sv = svd.singularValues();
  ASSERT_EQ(sv.size(), 6);
  EXPECT_GT(sv(5), 0.5);  // measured 0.557 (torque rows)
  // Force block: sum_k d_k d_k^T = (8/3) I, so the force capability is direction-free.
  const Mat3 DDt = A.topRows<3>() * A.topRows<3>().transpose();
  EXPECT_LT((DDt - (8.0 / 3.0) * Mat3::Identity()).norm(), 1e-12);
}

TEST(Rotors, ExactControlMarginsAtEveryAttitude) {
  // The attainable set {A f : 0 <= f <= 37} mapped to accelerations (F / m, J^-1 tau) is a
  // zonotope; each facet normal n is orthogonal to 5 generators and its offset is the
  // support h(n) = sum_k max(0, n . g_k). Hover at attitude R needs a = g R^T e_z, i.e. any
  // point g u with |u| = 1, so the worst-attitude slack of facet n is h(n) - g |n_lin|,
  // exactly (minimised over u in closed form). Dividing by |n_lin|, |n_ang| or |n| gives the
  // radius of the linear-only ball, the angular-only ball and the 6-D ball around hover
  // that stay attainable at EVERY attitude. Measured: 10.330 m/s^2, 88.19 rad/s^2, 10.260.
  const auto rotors = omnicopter_rotors();
  const AllocationMatrix A = allocation_matrix(rotors);
  const Mat3 J_inv = Vec3(0.12, 0.11, 0.18).asDiagonal().inverse();
  Eigen::Matrix<double, 6, 8> G;
  for (int k = 0; k < 8; ++k) {
    G.block<3, 1>(0, k) = 37.0 * A.block<3, 1>(0, k) / kMass;
    G.block<3, 1>(3, k) = 37.0 * J_inv * A.block<3, 1>(3, k);
  }
  double lin = 1e300, ang = 1e300, six = 1e300;
  int facets = 0;
  for (int mask = 0; mask < 256; ++mask) {
    if (__builtin_popcount(static_cast<unsigned>(mask)) != 5) continue;
    Eigen::MatrixXd M(6, 5);
    for (int k = 0, c = 0; k < 8; ++k)
      if (mask & (1 << k)) M.col(c++) = G.col(k);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU);
    if (svd.singularValues()(4) < 1e-9 * svd.singularValues()(0)) continue;
    for (double sign : {1.0, -1.0}) {
      const Vec6 n = sign * svd.matrixU().col(5);
      double h = 0.0;
      for (int k = 0; k < 8; ++k) h += std::max(0.0, n.dot(G.col(k)));
      const double slack = h - kG * n.head<3>().norm();
      six = std::min(six, slack);
      if (n.head<3>().norm() > 1e-12) lin = std::min(lin, slack / n.head<3>().norm());
      if (n.tail<3>().norm() > 1e-12) ang = std::min(ang, slack / n.tail<3>().norm());
      ++facets;
    }
  }
  EXPECT_GT(facets, 50);  // C(8,5) = 56 subsets, two sides each, minus degenerate ones
  EXPECT_NEAR(lin, 10.330, 1e-3);
  EXPECT_NEAR(ang, 88.19, 1e-2);
  EXPECT_NEAR(six, 10.260, 1e-3);
  // The brief's requirement (>= 3 m/s^2 and >= 3 rad/s^2 beyond hover) and the default
  // controller limits (5 m/s^2 with 7 rad/s^2 at once: sqrt(25 + 49) = 8.6 < 10.26).
  EXPECT_GT(lin, 3.0);
  EXPECT_GT(ang, 3.0);
  EXPECT_GT(six, std::hypot(5.0, 7.0));
}

TEST(Rotors, HoverPlusMarginIsExactAtAThousandAttitudes) {
  // Hover wrench in B: F = R^T (0, 0, m g) = 29.43 N in every direction; on top of it
  // +-3 m/s^2 (9 N) along each body axis and +-3 rad/s^2 (J_ii * 3 N m) about each body
  // axis, one at a time. All must be produced exactly with 0 <= f <= 37 N.
  const ThrustAllocator alloc(omnicopter_rotors());
  const Vec3 J(0.12, 0.11, 0.18);
  std::mt19937_64 rng(20240607);
  std::array<double, 8> f{};
  double worst_residual = 0.0, max_thrust = 0.0;
  int worst_iterations = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Quat q = random_attitude(rng);
    Wrench hover;
    hover.force_B = q.conjugate() * Vec3(0, 0, kMass * kG);
    for (int variant = 0; variant < 13; ++variant) {
      Wrench w = hover;
      if (variant > 0) {
        const int axis = (variant - 1) / 2;
        const double sign = (variant - 1) % 2 == 0 ? 1.0 : -1.0;
        if (axis < 3) w.force_B(axis) += sign * kMass * 3.0;
        else w.torque_B(axis - 3) += sign * J(axis - 3) * 3.0;
      }
      const AllocationResult r = alloc.allocate(w, f);
      ASSERT_TRUE(r.converged);
      ASSERT_FALSE(r.saturated) << "trial " << trial << " variant " << variant;
      ASSERT_LT(r.residual_norm, 1e-6);
      ASSERT_LT((alloc.wrench(f).to_vector() - w.to_vector()).norm(), 1e-6);
      for (double fi : f) {
        ASSERT_GE(fi, 0.0);
        ASSERT_LE(fi, 37.0);
        max_thrust = std::max(max_thrust, fi);
      }
      worst_residual = std::max(worst_residual, r.residual_norm);
      worst_iterations = std::max(worst_iterations, r.iterations);
    }
  }
  EXPECT_LT(max_thrust, 37.0);  // a real margin, not just the bound
  RecordProperty("worst_residual", std::to_string(worst_residual));
  RecordProperty("max_thrust_N", std::to_string(max_thrust));
  RecordProperty("worst_iterations", std::to_string(worst_iterations));
}

TEST(Rotors, AllocationIsOptimalForRandomWrenches) {
  // Feasible and infeasible wrenches alike satisfy the KKT conditions of the bounded
  // least-squares problem; feasible ones are exact.
  const ThrustAllocator alloc(omnicopter_rotors());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::array<double, 8> f{};
  int exact = 0, saturated = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = trial % 2 == 0 ? 20.0 : 150.0;
    Vec6 w6;
    for (int i = 0; i < 6; ++i) w6(i) = n(rng) * (i < 3 ? scale : scale / 10.0);
    const Wrench w = Wrench::from_vector(w6);
    const AllocationResult r = alloc.allocate(w, f);
    ASSERT_TRUE(r.converged);
    expect_kkt(alloc, w, f, AllocatorParams{}.thrust_regularization);
    if (r.saturated) ++saturated;
    else {
      ++exact;
      EXPECT_LT(r.residual_norm, 1e-6 * (1.0 + w6.norm()));
    }
  }
  EXPECT_GT(exact, 100);
  EXPECT_GT(saturated, 100);
}

TEST(Rotors, InfeasibleWrenchSaturatesWithinBounds) {
  // 2000 N forward is far beyond 8 x 37 N: the flag is set, thrusts stay in [0, 37], and
  // the result is the closest achievable (KKT), pointing forward.
  const ThrustAllocator alloc(omnicopter_rotors());
  std::array<double, 8> f{};
  Wrench w;
  w.force_B = Vec3(2000.0, 0, 0);
  const AllocationResult r = alloc.allocate(w, f);
  EXPECT_TRUE(r.saturated);
  EXPECT_TRUE(r.converged);
  for (double fi : f) {
    EXPECT_GE(fi, 0.0);
    EXPECT_LE(fi, 37.0);
  }
  expect_kkt(alloc, w, f, AllocatorParams{}.thrust_regularization);
  const Wrench got = alloc.wrench(f);
  EXPECT_GT(got.force_B.x(), 50.0);  // measured 78.9 N (traded against torque error)
  EXPECT_GT(r.residual_norm, 1000.0);
  EXPECT_NEAR(r.residual_norm, (got.to_vector() - w.to_vector()).norm(), 1e-9);

  Wrench bad;
  bad.force_B.x() = std::nan("");
  const AllocationResult rb = alloc.allocate(bad, f);
  EXPECT_TRUE(rb.saturated);
  for (double fi : f) EXPECT_EQ(fi, 0.0);
}

TEST(Rotors, AllocationIsDeterministic) {
  const ThrustAllocator alloc(omnicopter_rotors());
  Wrench w;
  w.force_B = Vec3(3.0, -20.0, 14.0);
  w.torque_B = Vec3(0.3, 0.1, -0.4);
  std::array<double, 8> a{}, b{};
  alloc.allocate(w, a);
  alloc.allocate(w, b);
  EXPECT_EQ(a, b);
}

TEST(Rotors, MotorLagReachesSixtyThreePercentAfterOneTimeConstant) {
  // First-order lag from zero thrust: f(tau) = (1 - e^-1) f_cmd = 0.632121 f_cmd, for any
  // step size (the lag is solved exactly). The mean-thrust wrench integrates to the exact
  // impulse f_cmd (t - tau (1 - e^{-t/tau})).
  RotorActuator act(omnicopter_rotors());
  act.reset();
  Wrench w;
  w.force_B = Vec3(5.0, -10.0, 29.43);
  w.torque_B = Vec3(0.2, -0.1, 0.3);
  std::array<double, 8> cmd{};
  const AllocationResult r = act.allocator().allocate(w, cmd);
  ASSERT_FALSE(r.saturated);
  Vec6 impulse = Vec6::Zero();
  for (int i = 0; i < 30; ++i) impulse += act.apply(w, 1e-3).to_vector() * 1e-3;
  const double frac = 1.0 - std::exp(-1.0);
  const auto thrust = act.rotor_thrusts_N();
  for (std::size_t i = 0; i < 8; ++i) {
    if (cmd[i] == 0.0) {
      EXPECT_EQ(thrust[i], 0.0);
      continue;
    }
    EXPECT_NEAR(thrust[i] / cmd[i], frac, 1e-3);
    EXPECT_NEAR(thrust[i] / cmd[i], 0.6321205588285577, 1e-12);
    EXPECT_EQ(act.rotor_commands_N()[i], cmd[i]);
  }
  // A f_cmd differs from w by the regularisation bias (~1e-8), so compare with A f_cmd.
  const Vec6 w_cmd = act.allocator().wrench(cmd).to_vector();
  EXPECT_LT((w_cmd - w.to_vector()).norm(), 1e-6);
  const double t = 0.03, tau = 0.03;
  EXPECT_LT((impulse - w_cmd * (t - tau * frac)).norm(), 1e-13);
  EXPECT_FALSE(act.saturated());
  // Long after the step the wrench is the commanded one.
  for (int i = 0; i < 1000; ++i) act.apply(w, 1e-3);
  EXPECT_LT((act.current_wrench_B().to_vector() - w_cmd).norm(), 1e-12);
}

TEST(Rotors, ResetTrimsTheActuator) {
  RotorActuator act(omnicopter_rotors());
  Wrench w;
  w.force_B = Vec3(0.0, 0.0, 29.43);
  act.reset(w);
  EXPECT_LT((act.current_wrench_B().to_vector() - w.to_vector()).norm(), 1e-7);
  EXPECT_LT((act.apply(w, 1e-3).to_vector() - w.to_vector()).norm(), 1e-7);
}

TEST(Rotors, ValidateRejectsADegenerateLayout) {
  // All rotors thrusting up: no downward force, rank 4 at most (no torque about z from
  // thrust; drag torque only) -> rejected with the field named.
  auto rotors = omnicopter_rotors();
  for (auto& r : rotors) r.thrust_dir_B = Vec3::UnitZ();
  auto problems = validate_rotors(rotors);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("rotors"), std::string::npos);

  // Full rank but not a positive span: the allocation matrix is fine, unidirectional
  // thrust is not (every rotor tilted up by 54.7 deg cannot push the body down).
  rotors = omnicopter_rotors();
  for (auto& r : rotors) r.thrust_dir_B.z() = std::abs(r.thrust_dir_B.z());
  problems = validate_rotors(rotors);
  ASSERT_FALSE(problems.empty());
  bool named = false;
  for (const auto& p : problems) named |= p.find("-fz") != std::string::npos;
  EXPECT_TRUE(named) << problems[0];

  rotors = omnicopter_rotors();
  rotors[3].max_thrust_N = -1.0;
  rotors[5].thrust_dir_B = Vec3(1, 1, 0);
  problems = validate_rotors(rotors);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("rotors[3].max_thrust_N"), std::string::npos);
  EXPECT_NE(problems[1].find("rotors[5].thrust_dir_B"), std::string::npos);
  EXPECT_THROW(ThrustAllocator{rotors}, std::invalid_argument);
}

TEST(BoxWrench, ClipsPerAxisAndLags) {
  BoxWrenchParams p;
  p.max_force_N = Vec3(10, 20, 30);
  p.max_torque_Nm = Vec3(1, 2, 3);
  p.time_constant_s = 0.0;
  BoxWrenchActuator act(p);
  Wrench w;
  w.force_B = Vec3(15, -5, -40);
  w.torque_B = Vec3(0.5, -2.5, 3.0);
  const Wrench got = act.apply(w, 1e-3);
  EXPECT_EQ(got.force_B, Vec3(10, -5, -30));
  EXPECT_EQ(got.torque_B, Vec3(0.5, -2, 3.0));
  EXPECT_TRUE(act.saturated());
  EXPECT_TRUE(act.rotor_thrusts_N().empty());
  Wrench small;
  small.force_B = Vec3(1, 2, 3);
  act.apply(small, 1e-3);
  EXPECT_FALSE(act.saturated());

  // With the lag: 63.2 % of a step after one time constant.
  BoxWrenchActuator lagged(BoxWrenchParams{});
  lagged.reset();
  for (int i = 0; i < 30; ++i) lagged.apply(small, 1e-3);
  EXPECT_NEAR(lagged.current_wrench_B().force_B.z() / 3.0, 1.0 - std::exp(-1.0), 1e-12);
}

}  // namespace
}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa::sim
