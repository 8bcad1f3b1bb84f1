#pragma once
// Distance queries against an obstacle point set (O_obs or O_u), behind one small
// interface so faster backends can replace the paper-faithful KD-tree.
//
// Boundary rule of eq. 1 (eq:threshold): a point o is "closer than r" to p iff
// dx*dx + dy*dy + dz*dz < r*r, evaluated in that order in double precision
// (strict: a point exactly at distance r is NOT a collision). Every backend and the
// brute-force oracle use this same expression (squared_distance below).
#include <cstddef>
#include <limits>
#include <memory>
#include <cmath>
#include <vector>

#include "omnidwa/geometry.hpp"

namespace omnidwa {

//! Largest |coordinate| an obstacle point may have [m]: beyond it squared distances and the
//! KD-tree's split values lose every digit (or overflow), so queries would silently be wrong.
inline constexpr double kMaxObstacleCoordinate_m = 1e9;

//! Throws std::invalid_argument naming `who`, the index and the value of the first point that
//! is not finite or has a coordinate beyond kMaxObstacleCoordinate_m. O(N); for constructors.
void check_obstacle_points(const std::vector<Vec3>& points_W, const char* who);

inline double squared_distance(const Vec3& a, const Vec3& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

//! Read-only distance queries. Implementations are thread-safe for concurrent queries
//! and do not allocate per query.
class DistanceQuery {
 public:
  virtual ~DistanceQuery() = default;
  //! True if some point o has squared_distance(p, o) < r*r.
  virtual bool any_closer_than(const Vec3& p_W, double r_m) const = 0;
  //! Squared distance to the nearest point (+inf when empty); its index in *index.
  virtual double nearest_squared(const Vec3& p_W, std::size_t* index = nullptr) const = 0;
  //! A lower bound of the distance to the nearest point (+inf when empty): the exact distance
  //! here; a backend may answer faster with a bound (FieldBackedMap). Used where any lower
  //! bound is enough (the planner's whole-rollout collision bound).
  virtual double distance_lower_bound(const Vec3& p_W) const { return std::sqrt(nearest_squared(p_W)); }
  //! Calls visit(point) for every point with squared distance < r*r. No allocation.
  template <class F>
  void for_each_within(const Vec3& p_W, double r_m, F&& visit) const;
  virtual std::size_t size() const = 0;
  virtual const std::vector<Vec3>& points() const = 0;

 protected:
  struct Visitor {
    virtual void operator()(const Vec3& o) = 0;
  };
  virtual void visit_within(const Vec3& p_W, double r_m, Visitor& v) const = 0;
};

template <class F>
void DistanceQuery::for_each_within(const Vec3& p_W, double r_m, F&& visit) const {
  struct Adapter final : Visitor {
    F& f;
    explicit Adapter(F& ff) : f(ff) {}
    void operator()(const Vec3& o) override { f(o); }
  } a(visit);
  visit_within(p_W, r_m, a);
}

//! The oracle: checks every point. O(N) per query; for tests and tiny sets.
class BruteForceMap final : public DistanceQuery {
 public:
  explicit BruteForceMap(std::vector<Vec3> points) : points_(std::move(points)) {}
  bool any_closer_than(const Vec3& p_W, double r_m) const override;
  double nearest_squared(const Vec3& p_W, std::size_t* index = nullptr) const override;
  std::size_t size() const override { return points_.size(); }
  const std::vector<Vec3>& points() const override { return points_; }

 protected:
  void visit_within(const Vec3& p_W, double r_m, Visitor& v) const override;

 private:
  std::vector<Vec3> points_;
};

//! The paper-faithful backend: a nanoflann KD-tree (the paper used PCL's KD-tree).
//! any_closer_than stops at the first point that decides the answer.
class KdTreeMap final : public DistanceQuery {
 public:
  //! Throws std::invalid_argument for a non-finite point or one beyond
  //! kMaxObstacleCoordinate_m (check_obstacle_points): one NaN would break the tree's splits
  //! and make queries miss points that are there.
  explicit KdTreeMap(std::vector<Vec3> points);
  ~KdTreeMap() override;
  KdTreeMap(const KdTreeMap&) = delete;
  KdTreeMap& operator=(const KdTreeMap&) = delete;

  bool any_closer_than(const Vec3& p_W, double r_m) const override;
  double nearest_squared(const Vec3& p_W, std::size_t* index = nullptr) const override;
  std::size_t size() const override { return points_.size(); }
  const std::vector<Vec3>& points() const override { return points_; }

 protected:
  void visit_within(const Vec3& p_W, double r_m, Visitor& v) const override;

 private:
  struct Index;
  std::vector<Vec3> points_;
  std::unique_ptr<Index> index_;
};

}  // namespace omnidwa
