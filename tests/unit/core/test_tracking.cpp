#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "omnidwa/tracking.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {
const double kNaN = std::nan("");
}  // namespace

TEST(Tracking, EuclideanClustersOnTwoBlobs) {
  // Blob A (5 points near the origin) and blob B (a 0.1 m square at x = 3), interleaved in
  // the input so that B holds the smallest index; a lone point, a pair, and a NaN.
  const std::vector<Vec3> pts{
      {3.0, 0, 0},    // 0 B
      {0, 0, 0},      // 1 A
      {0.1, 0, 0},    // 2 A
      {3.1, 0, 0},    // 3 B
      {0, 0.1, 0},    // 4 A
      {10, 0, 0},     // 5 lone
      {3.0, 0.1, 0},  // 6 B
      {0.1, 0.1, 0},  // 7 A
      {20, 0, 0},     // 8 pair
      {20.1, 0, 0},   // 9 pair
      {0.05, 0.05, 0.1},  // 10 A
      {kNaN, 0, 0},   // 11 ignored
      {3.1, 0.1, 0},  // 12 B
  };
  const auto c = euclidean_clusters(pts);  // tolerance 0.25, min 3
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].indices, (std::vector<std::size_t>{0, 3, 6, 12}));
  EXPECT_EQ(c[1].indices, (std::vector<std::size_t>{1, 2, 4, 7, 10}));
  // B: mean of the square's corners (3.05, 0.05, 0); radius = half diagonal 0.0707.
  EXPECT_NEAR((c[0].centroid_W - Vec3(3.05, 0.05, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(c[0].radius_m, std::sqrt(0.005), 1e-12);
  // A: x sum 0.25, y sum 0.25, z sum 0.1 over 5 -> (0.05, 0.05, 0.02).
  EXPECT_NEAR((c[1].centroid_W - Vec3(0.05, 0.05, 0.02)).norm(), 0.0, 1e-12);
  // max_points 4 drops A; min_points 1 keeps the lone point and the pair too.
  const auto small = euclidean_clusters(pts, 0.25, 3, 4);
  ASSERT_EQ(small.size(), 1u);
  EXPECT_EQ(small[0].indices.size(), 4u);
  const auto all = euclidean_clusters(pts, 0.25, 1);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[2].indices, (std::vector<std::size_t>{5}));
  EXPECT_EQ(all[3].indices, (std::vector<std::size_t>{8, 9}));
}

TEST(Tracking, ClustersAreTransitive) {
  // A chain of 10 points 0.2 m apart is one cluster at tolerance 0.25 (though its ends
  // are 1.8 m apart) and ten singletons at 0.15.
  std::vector<Vec3> chain;
  for (int i = 0; i < 10; ++i) chain.emplace_back(0.2 * i, 0, 0);
  EXPECT_EQ(euclidean_clusters(chain, 0.25, 3).size(), 1u);
  EXPECT_EQ(euclidean_clusters(chain, 0.15, 1).size(), 10u);
  EXPECT_TRUE(euclidean_clusters(chain, 0.15, 2).empty());
  EXPECT_TRUE(euclidean_clusters({}, 0.25).empty());
  EXPECT_TRUE(euclidean_clusters(chain, kNaN).empty());
}

TEST(Tracking, KalmanOneStepHandComputed) {
  // Axis-separable case. Per axis the state is (p, v), P0 = diag(1, 4); q = 3, sigma = 1,
  // dt = 1. x axis: (0, 1); y axis: (1, -1); z axis: (0, 0).
  //   F = [1 1; 0 1]: F P0 F^T = [5 4; 4 4];  Q = q [1/3 1/2; 1/2 1] = [1 1.5; 1.5 3]
  //   P- = [6 5.5; 5.5 7] on every axis; x- = x: (1, 1), y: (0, -1), z: (0, 0).
  // Measurement z = (2, 0, 0): S = 6 + 1 = 7, K = (6/7, 5.5/7).
  //   x: innovation 1 -> p = 1 + 6/7 = 1.857143, v = 1 + 5.5/7 = 1.785714
  //   y, z: innovation 0 -> unchanged.
  //   P+ = [6 - 36/7, 5.5 - 33/7; ., 7 - 30.25/7] = [6/7 5.5/7; 5.5/7 18.75/7] every axis.
  Vec6 x0;
  x0 << 0, 1, 0, 1, -1, 0;  // [px py pz vx vy vz]
  Mat6 P0 = Mat6::Zero();
  P0.diagonal() << 1, 1, 1, 4, 4, 4;
  ConstantVelocityKF kf(x0, P0, 3.0, 1.0);
  ASSERT_TRUE(kf.predict(1.0));
  EXPECT_NEAR((kf.position() - Vec3(1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((kf.velocity() - Vec3(1, -1, 0)).norm(), 0.0, 1e-15);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(kf.covariance()(a, a), 6.0, 1e-12);
    EXPECT_NEAR(kf.covariance()(a, a + 3), 5.5, 1e-12);
    EXPECT_NEAR(kf.covariance()(a + 3, a + 3), 7.0, 1e-12);
  }
  // Mahalanobis of z: y = (1, 0, 0), S = 7 I -> 1/7.
  EXPECT_NEAR(kf.mahalanobis_squared(Vec3(2, 0, 0)), 1.0 / 7.0, 1e-14);
  ASSERT_TRUE(kf.update(Vec3(2, 0, 0)));
  EXPECT_NEAR(kf.position().x(), 1.0 + 6.0 / 7.0, 1e-12);
  EXPECT_NEAR(kf.velocity().x(), 1.0 + 5.5 / 7.0, 1e-12);
  EXPECT_NEAR(kf.position().y(), 0.0, 1e-12);
  EXPECT_NEAR(kf.velocity().y(), -1.0, 1e-12);
  EXPECT_NEAR(kf.position().z(), 0.0, 1e-12);
  EXPECT_NEAR(kf.velocity().z(), 0.0, 1e-12);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(kf.position_covariance()(a, a), 6.0 / 7.0, 1e-12);
    EXPECT_NEAR(kf.covariance()(a, a + 3), 5.5 / 7.0, 1e-12);
    EXPECT_NEAR(kf.velocity_covariance()(a, a), 18.75 / 7.0, 1e-12);
  }
  // No coupling across axes.
  EXPECT_NEAR(kf.covariance()(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(kf.covariance()(0, 4), 0.0, 1e-15);
  EXPECT_NEAR((kf.covariance() - kf.covariance().transpose()).norm(), 0.0, 1e-15);
  // Invalid input changes nothing.
  const Vec6 before = kf.state();
  EXPECT_FALSE(kf.predict(-0.1));
  EXPECT_FALSE(kf.predict(kNaN));
  EXPECT_FALSE(kf.update(Vec3(kNaN, 0, 0)));
  EXPECT_EQ(kf.state(), before);
}

TEST(Tracking, VelocityConvergesOnANoisyTarget) {
  // A constant-velocity target: low process noise. The velocity random walk of the model
  // is q dt per step: q = 0.1 m^2/s^3 gives a steady-state velocity std of 0.13 m/s at
  // 10 Hz and 2 cm noise (tracking index sqrt(q dt^3) / sigma = 0.5), q = 0.01 0.056 m/s,
  // q = 0.001 (index 0.05) 0.024 m/s.
  ThreatTrackerParams p;
  p.sigma_m = 0.02;
  p.q_m2ps3 = 0.001;
  ThreatTracker tracker(p);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.02);
  // 1 m/s along x, measured every 0.1 s with 2 cm noise per axis, 20 measurements.
  for (int k = 0; k < 20; ++k) {
    const double t = 0.1 * k;
    const Vec3 z = Vec3(t, 0.5, 1.0) + Vec3(noise(rng), noise(rng), noise(rng));
    ASSERT_EQ(tracker.update({z}, {0.2}, t), TrackerStatus::Ok);
  }
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const Track& tr = tracker.tracks()[0];
  EXPECT_EQ(tr.hits, 20);
  EXPECT_TRUE(tr.confirmed);
  EXPECT_LT((tr.kf.velocity() - Vec3(1, 0, 0)).norm(), 0.05) << tr.kf.velocity().transpose();
  EXPECT_LT(std::sqrt(tr.kf.velocity_covariance()(0, 0)), 0.03);
}

TEST(Tracking, TwoCrossingTargetsStayAssociated) {
  ThreatTrackerParams p;
  p.sigma_m = 0.02;
  p.q_m2ps3 = 0.01;
  ThreatTracker tracker(p);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.02);
  // A flies +x along y = 0; B flies +y along x = 0.2; at t = 2 s they are 0.2 m apart
  // (10 measurement sigmas), so each prediction must pick its own target through the
  // crossing. The ids seen at t = 1.5 s must follow the same targets to t = 4 s.
  auto A = [](double t) { return Vec3(-2 + t, 0, 1); };
  auto B = [](double t) { return Vec3(0.2, -2 + t, 1); };
  auto track_near = [&](const Vec3& x) -> const Track* {
    for (const auto& tr : tracker.tracks())
      if ((tr.kf.position() - x).norm() < 0.1) return &tr;
    return nullptr;
  };
  int id_a = -1, id_b = -1;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 * k;
    const Vec3 za = A(t) + Vec3(noise(rng), noise(rng), noise(rng));
    const Vec3 zb = B(t) + Vec3(noise(rng), noise(rng), noise(rng));
    // The cluster order alternates, so association cannot lean on the input order.
    if (k % 2 == 0) tracker.update({za, zb}, {0.1, 0.1}, t);
    else tracker.update({zb, za}, {0.1, 0.1}, t);
    if (k < 10) continue;
    ASSERT_EQ(tracker.tracks().size(), 2u) << "t = " << t;
    const Track* ta = track_near(A(t));
    const Track* tb = track_near(B(t));
    ASSERT_TRUE(ta && tb) << "t = " << t;
    if (k == 15) id_a = ta->id, id_b = tb->id;
    if (k >= 15) {
      EXPECT_EQ(ta->id, id_a) << "t = " << t;
      EXPECT_EQ(tb->id, id_b) << "t = " << t;
    }
  }
  EXPECT_NE(id_a, id_b);
  EXPECT_LT((track_near(A(4.0))->kf.velocity() - Vec3(1, 0, 0)).norm(), 0.15);
  EXPECT_LT((track_near(B(4.0))->kf.velocity() - Vec3(0, 1, 0)).norm(), 0.15);
  EXPECT_EQ(tracker.last_update().associated, 2u);
}

TEST(Tracking, TrackPrecedenceAndSpawnGate) {
  ThreatTrackerParams p;
  p.sigma_m = 0.02;
  p.q_m2ps3 = 0.01;
  ThreatTracker tracker(p);
  // A confirmed, still track at the origin (noise-free measurements for 5 frames).
  for (int k = 0; k < 5; ++k) tracker.update({Vec3(0, 0, 1)}, {0.1}, 0.1 * k);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  ASSERT_TRUE(tracker.tracks()[0].confirmed);
  // A measurement just outside its 99 % gate (but inside the spawn gate) is a miss, not a
  // new object: no new track.
  const Track before = tracker.tracks()[0];
  Vec3 z(0, 0, 1);
  {
    // Scale an x offset so that d^2 = 20 (between 11.34 and 50).
    ConstantVelocityKF kf = before.kf;
    kf.predict(0.1);
    const double d2_unit = kf.mahalanobis_squared(Vec3(1, 0, 1));  // d^2 of a 1 m offset
    z.x() = std::sqrt(20.0 / d2_unit);
  }
  tracker.update({z}, {0.1}, 0.5);
  EXPECT_EQ(tracker.last_update().associated, 0u);
  EXPECT_EQ(tracker.last_update().spawn_suppressed, 1u);
  EXPECT_EQ(tracker.last_update().created, 0u);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].misses, 1);
  // A cluster far away starts a tentative track; a tentative track dies at its first miss.
  tracker.update({Vec3(0, 0, 1), Vec3(5, 0, 1)}, {0.1, 0.1}, 0.6);
  EXPECT_EQ(tracker.last_update().created, 1u);
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_FALSE(tracker.tracks()[1].confirmed);
  tracker.update({Vec3(0, 0, 1)}, {0.1}, 0.7);
  EXPECT_EQ(tracker.last_update().deleted, 1u);
  EXPECT_EQ(tracker.tracks().size(), 1u);
  // Precedence: a tentative track born next to the confirmed one (wide covariance, so its
  // Mahalanobis distance to the next measurement is the smaller) does not steal it.
  tracker.update({Vec3(0, 0, 1), Vec3(0.3, 0, 1)}, {0.1, 0.1}, 0.8);  // 0.3 m: outside the spawn gate
  ASSERT_EQ(tracker.tracks().size(), 2u);
  // next: 6 cm from the confirmed track (d^2 ~ 0.06^2 / 0.0007 ~ 5, inside its gate) and
  // 24 cm from the tentative one (d^2 ~ 0.24^2 / 0.25 ~ 0.23).
  const Vec3 next(0.06, 0, 1);
  ConstantVelocityKF confirmed = tracker.tracks()[0].kf, tentative = tracker.tracks()[1].kf;
  confirmed.predict(0.1);
  tentative.predict(0.1);
  ASSERT_LT(tentative.mahalanobis_squared(next), confirmed.mahalanobis_squared(next));
  ASSERT_LE(confirmed.mahalanobis_squared(next), p.gate_chi2);
  tracker.update({next}, {0.1}, 0.9);
  ASSERT_EQ(tracker.tracks().size(), 1u) << "the tentative track missed and was deleted";
  EXPECT_EQ(tracker.tracks()[0].id, before.id);
  EXPECT_EQ(tracker.tracks()[0].misses, 0);
}

TEST(Tracking, OnlyFastConfirmedTracksAreThreats) {
  ThreatTrackerParams p;  // confirm 3 hits, 0.5 m/s, max 3 misses, age 0.5 s
  p.sigma_m = 0.02;
  p.q_m2ps3 = 0.1;
  ThreatTracker tracker(p);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 0.02);
  auto slow = [](double t) { return Vec3(0.1 * t, 3, 1); };   // 0.1 m/s
  auto fast = [](double t) { return Vec3(-5 + 1.0 * t, 0, 1); };  // 1 m/s
  for (int k = 0; k < 20; ++k) {
    const double t = 0.1 * k;
    tracker.update({slow(t) + Vec3(noise(rng), noise(rng), noise(rng)),
                    fast(t) + Vec3(noise(rng), noise(rng), noise(rng))},
                   {0.15, 0.3}, t);
    if (k == 1) {
      EXPECT_TRUE(tracker.threats(t).empty()) << "2 hits: not confirmed yet";
    }
  }
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_LT(tracker.tracks()[0].kf.velocity().norm(), 0.5);
  const auto th = tracker.threats(1.9);
  ASSERT_EQ(th.size(), 1u) << "the 0.1 m/s target must not be a threat";
  const Track& f = tracker.tracks()[1];
  EXPECT_EQ(th[0].id, f.id);
  EXPECT_EQ(th[0].p_W, f.kf.position());
  EXPECT_EQ(th[0].v_W, f.kf.velocity());
  EXPECT_DOUBLE_EQ(th[0].stamp_s, 1.9);
  EXPECT_DOUBLE_EQ(th[0].radius_m, 0.3);
  EXPECT_EQ(th[0].covariance, f.kf.covariance());
  EXPECT_TRUE(th[0].is_valid());

  // Misses: a track survives max_misses (3) empty frames and is deleted at the 4th; its
  // threat is dropped once its last hit is older than max_threat_age_s (0.5 s).
  tracker.update({}, {}, 2.0);
  EXPECT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.threats(2.0).size(), 1u);  // last hit at 1.9 s
  EXPECT_TRUE(tracker.threats(2.5).empty());   // 0.6 s old
  tracker.update({}, {}, 2.1);
  tracker.update({}, {}, 2.2);
  EXPECT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[1].misses, 3);
  tracker.update({}, {}, 2.3);
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(Tracking, TrackerRejectsInvalidInput) {
  ThreatTracker tracker;
  EXPECT_EQ(tracker.update({Vec3(0, 0, 0)}, {}, 0.0), TrackerStatus::InvalidInput);  // sizes differ
  EXPECT_EQ(tracker.update({Vec3(0, 0, 0)}, {0.1}, kNaN), TrackerStatus::InvalidInput);
  EXPECT_EQ(tracker.update({Vec3(0, 0, 0), Vec3(kNaN, 0, 0)}, {0.1, 0.1}, 1.0), TrackerStatus::Ok);
  EXPECT_EQ(tracker.tracks().size(), 1u) << "the NaN centroid starts no track";
  EXPECT_EQ(tracker.update({Vec3(0, 0, 0)}, {0.1}, 0.5), TrackerStatus::InvalidInput) << "time went back";
  ThreatTrackerParams p;
  p.gate_chi2 = -1;
  ThreatTracker broken(p);
  ASSERT_EQ(broken.problems().size(), 1u);
  EXPECT_NE(broken.problems()[0].find("tracker.gate_chi2 must be finite and > 0, got -1"), std::string::npos);
  EXPECT_EQ(broken.update({}, {}, 0.0), TrackerStatus::InvalidInput);
}
}  // namespace OMNIDWA_UNITY_ID
