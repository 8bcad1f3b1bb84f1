#include "omnidwa/tracking.hpp"
#include "omnidwa/config/reactive_settings.hpp"
#include "omnidwa/validation.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/vehicle.hpp"  // format_number

namespace omnidwa {
namespace {

}  // namespace

std::vector<Cluster> euclidean_clusters(const std::vector<Vec3>& points, double tolerance_m, std::size_t min_points,
                                        std::size_t max_points) {
  std::vector<Cluster> out;
  if (!(tolerance_m > 0.0) || !std::isfinite(tolerance_m)) return out;
  // Tree over the finite points; finite_idx maps a tree index back to the input index.
  std::vector<Vec3> finite;
  std::vector<std::size_t> finite_idx;
  finite.reserve(points.size());
  finite_idx.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (all_finite(points[i])) finite.push_back(points[i]), finite_idx.push_back(i);
  const KdTreeMap tree(std::move(finite));
  const std::vector<Vec3>& pts = tree.points();
  const Vec3* base = pts.data();

  std::vector<char> visited(pts.size(), 0);
  std::vector<std::size_t> queue;
  for (std::size_t seed = 0; seed < pts.size(); ++seed) {
    if (visited[seed]) continue;
    // BFS from the lowest unvisited index: it is the smallest index of its component, so the
    // clusters come out ordered by their smallest point index.
    queue.clear();
    queue.push_back(seed);
    visited[seed] = 1;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      tree.for_each_within(pts[queue[head]], tolerance_m, [&](const Vec3& o) {
        const std::size_t j = static_cast<std::size_t>(&o - base);  // o refers into tree.points()
        if (j < pts.size() && !visited[j]) {
          visited[j] = 1;
          queue.push_back(j);
        }
      });
    }
    if (queue.size() < min_points || queue.size() > max_points) continue;
    Cluster c;
    c.indices.reserve(queue.size());
    for (const std::size_t j : queue) c.indices.push_back(finite_idx[j]);
    std::sort(c.indices.begin(), c.indices.end());
    for (const std::size_t i : c.indices) c.centroid_W += points[i];
    c.centroid_W /= static_cast<double>(c.indices.size());
    for (const std::size_t i : c.indices) c.radius_m = std::max(c.radius_m, (points[i] - c.centroid_W).norm());
    out.push_back(std::move(c));
  }
  return out;
}

ConstantVelocityKF::ConstantVelocityKF(const Vec6& x0, const Mat6& P0, double q_m2ps3, double sigma_m)
    : x_(x0), P_(P0), q_(q_m2ps3), sigma_(sigma_m) {}

ConstantVelocityKF ConstantVelocityKF::from_measurement(const Vec3& z_W, double velocity_std_mps, double q_m2ps3,
                                                        double sigma_m) {
  Vec6 x = Vec6::Zero();
  x.head<3>() = z_W;
  Mat6 P = Mat6::Zero();
  P.topLeftCorner<3, 3>() = sigma_m * sigma_m * Mat3::Identity();
  P.bottomRightCorner<3, 3>() = velocity_std_mps * velocity_std_mps * Mat3::Identity();
  return ConstantVelocityKF(x, P, q_m2ps3, sigma_m);
}

bool ConstantVelocityKF::predict(double dt) {
  if (!std::isfinite(dt) || dt < 0.0) return false;
  if (dt == 0.0) return true;
  Mat6 F = Mat6::Identity();
  F.topRightCorner<3, 3>() = dt * Mat3::Identity();
  Mat6 Q = Mat6::Zero();
  const Mat3 I = Mat3::Identity();
  Q.topLeftCorner<3, 3>() = (dt * dt * dt / 3.0) * I;
  Q.topRightCorner<3, 3>() = (dt * dt / 2.0) * I;
  Q.bottomLeftCorner<3, 3>() = (dt * dt / 2.0) * I;
  Q.bottomRightCorner<3, 3>() = dt * I;
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + q_ * Q;
  P_ = 0.5 * (P_ + P_.transpose());
  return true;
}

bool ConstantVelocityKF::update(const Vec3& z) {
  if (!all_finite(z)) return false;
  const Mat3 R = sigma_ * sigma_ * Mat3::Identity();
  const Mat3 S = P_.topLeftCorner<3, 3>() + R;
  // K = P H^T S^-1 = P[:, 0:3] S^-1 (S symmetric positive definite).
  const Eigen::Matrix<double, 6, 3> PHt = P_.leftCols<3>();
  const Eigen::Matrix<double, 6, 3> K = S.llt().solve(PHt.transpose()).transpose();
  const Vec3 y = z - x_.head<3>();
  x_ += K * y;
  Mat6 IKH = Mat6::Identity();
  IKH.leftCols<3>() -= K;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();  // Joseph form
  P_ = 0.5 * (P_ + P_.transpose());
  return true;
}

double ConstantVelocityKF::mahalanobis_squared(const Vec3& z) const {
  const Mat3 S = P_.topLeftCorner<3, 3>() + sigma_ * sigma_ * Mat3::Identity();
  const Vec3 y = z - x_.head<3>();
  return y.dot(S.llt().solve(y));
}

std::vector<std::string> ThreatTrackerParams::validate() const {
  std::vector<std::string> p = config::range_problems(*this, "tracker");
  if (!std::isfinite(spawn_gate_chi2) || spawn_gate_chi2 < gate_chi2)
    p.push_back("tracker.spawn_gate_chi2 must be finite and >= gate_chi2 (" + format_number(gate_chi2) + "), got " +
                format_number(spawn_gate_chi2));
  return p;
}


ThreatTracker::ThreatTracker(ThreatTrackerParams params) : params_(params), problems_(params.validate()) {}

TrackerStatus ThreatTracker::update(const std::vector<Vec3>& centroids, const std::vector<double>& radii, double t) {
  if (!problems_.empty() || centroids.size() != radii.size() || !std::isfinite(t) || (started_ && t < last_t_s_))
    return TrackerStatus::InvalidInput;
  started_ = true;
  last_t_s_ = t;
  stats_ = {};
  auto usable = [&](std::size_t j) { return all_finite(centroids[j]) && std::isfinite(radii[j]) && radii[j] >= 0.0; };
  for (std::size_t j = 0; j < centroids.size(); ++j) stats_.skipped += !usable(j);

  for (auto& tr : tracks_) {
    tr.kf.predict(t - tr.time_s);
    tr.time_s = t;
  }
  // Gated pairs, then greedy assignment: confirmed tracks first, each class in increasing
  // distance (global nearest neighbour with track precedence).
  pairs_.clear();
  cluster_min_d2_.assign(centroids.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    for (std::size_t j = 0; j < centroids.size(); ++j) {
      if (!usable(j)) continue;
      const double d2 = tracks_[i].kf.mahalanobis_squared(centroids[j]);
      if (tracks_[i].confirmed) cluster_min_d2_[j] = std::min(cluster_min_d2_[j], d2);
      if (d2 <= params_.gate_chi2) pairs_.push_back({!tracks_[i].confirmed, d2, i, j});
    }
  std::sort(pairs_.begin(), pairs_.end(), [](const Pair& a, const Pair& b) {
    if (a.tentative != b.tentative) return !a.tentative;
    if (a.d2 != b.d2) return a.d2 < b.d2;
    if (a.track != b.track) return a.track < b.track;
    return a.cluster < b.cluster;
  });
  std::vector<char> track_used(tracks_.size(), 0), cluster_used(centroids.size(), 0);
  for (const Pair& pr : pairs_) {
    if (track_used[pr.track] || cluster_used[pr.cluster]) continue;
    track_used[pr.track] = cluster_used[pr.cluster] = 1;
    Track& tr = tracks_[pr.track];
    tr.kf.update(centroids[pr.cluster]);
    tr.radius_m = radii[pr.cluster];
    tr.last_hit_s = t;
    ++tr.hits;
    tr.misses = 0;
    if (tr.hits >= params_.confirm_hits) tr.confirmed = true;
    ++stats_.associated;
  }
  std::size_t w = 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (!track_used[i] && (++tracks_[i].misses > params_.max_misses || !tracks_[i].confirmed)) {  // deleted
      ++stats_.deleted;
      continue;
    }
    if (w != i) tracks_[w] = tracks_[i];
    ++w;
  }
  tracks_.resize(w);
  for (std::size_t j = 0; j < centroids.size(); ++j) {
    if (cluster_used[j] || !usable(j) || tracks_.size() >= params_.max_tracks) continue;
    if (cluster_min_d2_[j] <= params_.spawn_gate_chi2) {
      ++stats_.spawn_suppressed;
      continue;
    }
    Track tr;
    tr.id = next_id_++;
    tr.kf = ConstantVelocityKF::from_measurement(centroids[j], params_.initial_velocity_std_mps, params_.q_m2ps3,
                                                 params_.sigma_m);
    tr.time_s = tr.last_hit_s = t;
    tr.radius_m = radii[j];
    tr.hits = 1;
    tr.confirmed = params_.confirm_hits <= 1;
    tracks_.push_back(tr);
    ++stats_.created;
  }
  return TrackerStatus::Ok;
}

std::vector<ThreatMessage> ThreatTracker::threats(double now_s) const {
  std::vector<ThreatMessage> out;
  if (!std::isfinite(now_s)) return out;
  for (const auto& tr : tracks_) {
    if (!tr.confirmed || !(tr.kf.velocity().norm() > params_.speed_threshold_mps)) continue;
    if (now_s - tr.last_hit_s > params_.max_threat_age_s) continue;
    ThreatMessage m;
    m.p_W = tr.kf.position();
    m.v_W = tr.kf.velocity();
    m.stamp_s = tr.time_s;
    m.radius_m = tr.radius_m;
    m.covariance = tr.kf.covariance();
    m.id = tr.id;
    out.push_back(m);
  }
  return out;
}

}  // namespace omnidwa
