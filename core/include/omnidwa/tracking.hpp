#pragma once
// Threats from perception (the paper's future work, section II-D: "clustering, tracking, and
// state estimation using Kalman filtering"): Euclidean clustering of obstacle points, a
// constant-velocity Kalman filter per cluster track, and a tracker that publishes
// ThreatMessage for confirmed tracks moving faster than a threshold.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "omnidwa/evasion.hpp"

namespace omnidwa {

using Vec6 = Eigen::Matrix<double, 6, 1>;

struct Cluster {
  std::vector<std::size_t> indices;  //!< into the input points, ascending
  Vec3 centroid_W = Vec3::Zero();
  double radius_m = 0.0;             //!< largest distance of a member to the centroid
};

//! Euclidean clusters: connected components of the graph linking points closer than
//! tolerance_m (strict <, the eq. 1 rule), found by BFS over KdTreeMap radius searches.
//! Clusters with fewer than min_points or more than max_points members are dropped.
//! Deterministic: clusters ordered by their smallest point index. Non-finite points are
//! ignored. Allocates (setup-rate code, not the planner's hot path).
std::vector<Cluster> euclidean_clusters(const std::vector<Vec3>& points, double tolerance_m = 0.25,
                                        std::size_t min_points = 3,
                                        std::size_t max_points = std::numeric_limits<std::size_t>::max());

//! Constant-velocity Kalman filter, state x = [p_W; v_W] (6-D), position measurements.
//!   predict(dt): x <- F x, P <- F P F^T + Q,  F = [I, dt I; 0, I],
//!                Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I]  (white-acceleration model,
//!                q = acceleration power spectral density [m^2/s^3])
//!   update(z):   H = [I 0], R = sigma^2 I, S = H P H^T + R, K = P H^T S^-1,
//!                x <- x + K (z - H x), P <- (I - K H) P (I - K H)^T + K R K^T (Joseph form)
class ConstantVelocityKF {
 public:
  ConstantVelocityKF() = default;
  //! Starts at x0 with covariance P0.
  ConstantVelocityKF(const Vec6& x0, const Mat6& P0, double q_m2ps3, double sigma_m);
  //! Starts at position z with zero velocity: P0 = diag(sigma^2 I, velocity_std^2 I).
  static ConstantVelocityKF from_measurement(const Vec3& z_W, double velocity_std_mps, double q_m2ps3,
                                             double sigma_m);

  //! False (no change) for dt < 0 or non-finite dt. No allocation.
  bool predict(double dt_s);
  //! False (no change) for a non-finite z. No allocation.
  bool update(const Vec3& z_W);
  //! Squared Mahalanobis distance of z to the predicted measurement, y^T S^-1 y.
  double mahalanobis_squared(const Vec3& z_W) const;

  const Vec6& state() const { return x_; }
  const Mat6& covariance() const { return P_; }
  Vec3 position() const { return x_.head<3>(); }
  Vec3 velocity() const { return x_.tail<3>(); }
  Mat3 position_covariance() const { return P_.topLeftCorner<3, 3>(); }
  Mat3 velocity_covariance() const { return P_.bottomRightCorner<3, 3>(); }
  double q() const { return q_; }
  double sigma() const { return sigma_; }

 private:
  Vec6 x_ = Vec6::Zero();
  Mat6 P_ = Mat6::Identity();
  double q_ = 1.0, sigma_ = 0.05;
};

struct ThreatTrackerParams {
  double gate_chi2 = 11.34;          //!< Mahalanobis gate, chi-square 3 DoF (99 %)
  //! An unassociated cluster within this squared Mahalanobis distance of a CONFIRMED track
  //! starts no new track: 1 % of a track's own measurements fall outside the 99 % gate, and
  //! such a measurement is a missed association, not a new object (chi-square 3 DoF: 50 ~
  //! 1e-10). Tentative tracks do not suppress: their wide covariance would cover metres.
  double spawn_gate_chi2 = 50.0;
  int confirm_hits = 3;              //!< confirmed after this many consecutive hits; a
                                     //!< tentative track is deleted at its first miss
  int max_misses = 3;                //!< a confirmed track is deleted after more than this
                                     //!< many consecutive misses
  double speed_threshold_mps = 0.5;  //!< only tracks faster than this are threats
  double q_m2ps3 = 1.0;              //!< process noise (white acceleration PSD)
  double sigma_m = 0.05;             //!< measurement noise std dev per axis
  double initial_velocity_std_mps = 5.0;  //!< velocity std dev of a new track
  double max_threat_age_s = 0.5;     //!< threats(now) skips tracks not updated for this long
  std::size_t max_tracks = 64;       //!< clusters beyond this many tracks start none
  std::vector<std::string> validate() const;
};

struct Track {
  int id = -1;
  ConstantVelocityKF kf;
  double time_s = 0.0;        //!< time of the filter's state (last predict)
  double last_hit_s = 0.0;    //!< time of the last associated measurement
  double radius_m = 0.0;      //!< radius of the last associated cluster
  int hits = 0;               //!< associated measurements (including the first)
  int misses = 0;             //!< consecutive updates without a measurement
  bool confirmed = false;     //!< hits reached confirm_hits once
};

enum class TrackerStatus { Ok, InvalidInput };

//! What the last update() did.
struct TrackerUpdateStats {
  std::size_t associated = 0;
  std::size_t created = 0;
  std::size_t deleted = 0;
  std::size_t spawn_suppressed = 0;  //!< unassociated clusters inside some track's spawn gate
  std::size_t skipped = 0;           //!< non-finite centroids or radii
};

class ThreatTracker {
 public:
  explicit ThreatTracker(ThreatTrackerParams params = {});

  //! One frame of cluster centroids (world frame) and radii at time t_s: predict every
  //! track to t_s; gate each (track, cluster) pair by the squared Mahalanobis distance <=
  //! gate_chi2; assign greedily, confirmed tracks before tentative ones (track precedence:
  //! a new track's wide covariance would otherwise give it the smaller distance and let it
  //! steal an established track's measurement), each in increasing distance (ties: lower
  //! track index, then lower cluster index) - global nearest neighbour, deterministic;
  //! update the assigned tracks; a miss for the others (a tentative track is deleted, a
  //! confirmed one when misses > max_misses); a new track per unassigned cluster outside
  //! every confirmed track's spawn gate, in cluster order.
  //! InvalidInput (nothing changes) for invalid params, sizes that differ, a non-finite t_s
  //! or t_s earlier than the last update; non-finite centroids or radii are skipped.
  TrackerStatus update(const std::vector<Vec3>& cluster_centroids, const std::vector<double>& cluster_radii,
                       double t_s);

  //! ThreatMessage for every confirmed track with |v| > speed_threshold_mps whose last hit
  //! is at most max_threat_age_s before now_s: p, v and the [p, v] covariance at the track's
  //! time (stamp_s = that time; compute_cpa compensates the latency), radius, id.
  std::vector<ThreatMessage> threats(double now_s) const;

  const std::vector<Track>& tracks() const { return tracks_; }
  const TrackerUpdateStats& last_update() const { return stats_; }
  const ThreatTrackerParams& params() const { return params_; }
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  ThreatTrackerParams params_;
  std::vector<std::string> problems_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
  bool started_ = false;
  double last_t_s_ = 0.0;
  struct Pair {
    bool tentative;
    double d2;
    std::size_t track, cluster;
  };
  std::vector<Pair> pairs_;  // scratch
  std::vector<double> cluster_min_d2_;  // scratch: per cluster, min distance to a confirmed track
  TrackerUpdateStats stats_;
};

}  // namespace omnidwa
