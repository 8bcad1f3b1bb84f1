#include "omnidwa/obstacle_map.hpp"

#include <nanoflann.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "omnidwa/validation.hpp"

namespace omnidwa {
namespace {

struct CloudAdaptor {
  const std::vector<Vec3>* pts;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return (*pts)[i][static_cast<int>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                                 CloudAdaptor, 3, std::size_t>;

// Pruning radius slightly larger than r^2 so the tree's incremental box distances can
// never prune a point that the exact test (squared_distance < r^2) would accept; every
// candidate is then decided by the exact expression shared with the oracle.
inline double pruning_radius2(double r) { return r * r * (1.0 + 1e-9) + 1e-300; }

// Stops the search at the first point that is exactly closer than r.
struct AnyWithin {
  const std::vector<Vec3>& pts;
  const Vec3& p;
  double r2, prune2;
  bool found = false;
  void init() {}
  std::size_t size() const { return found ? 1 : 0; }
  bool full() const { return true; }
  double worstDist() const { return prune2; }
  bool addPoint(double, std::size_t i) {
    if (squared_distance(p, pts[i]) < r2) {
      found = true;
      return false;
    }
    return true;
  }
};

template <class V>
struct VisitWithin {
  const std::vector<Vec3>& pts;
  const Vec3& p;
  double r2, prune2;
  V& visit;
  void init() {}
  std::size_t size() const { return 0; }
  bool full() const { return true; }
  double worstDist() const { return prune2; }
  bool addPoint(double, std::size_t i) {
    if (squared_distance(p, pts[i]) < r2) visit(pts[i]);
    return true;
  }
};

}  // namespace

void check_obstacle_points(const std::vector<Vec3>& points, const char* who) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!all_finite(p))
      throw std::invalid_argument(std::string(who) + ": obstacle point " + std::to_string(i) + " of " +
                                  std::to_string(points.size()) + " is not finite: " + format_vec(p));
    if (p.cwiseAbs().maxCoeff() > kMaxObstacleCoordinate_m)
      throw std::invalid_argument(std::string(who) + ": obstacle point " + std::to_string(i) + " of " +
                                  std::to_string(points.size()) + " " + format_vec(p) +
                                  " is beyond the largest coordinate, 1e9 m");
  }
}

// ---- brute force (the oracle)
bool BruteForceMap::any_closer_than(const Vec3& p, double r) const {
  const double r2 = r * r;
  for (const auto& o : points_)
    if (squared_distance(p, o) < r2) return true;
  return false;
}

double BruteForceMap::nearest_squared(const Vec3& p, std::size_t* index) const {
  double best = std::numeric_limits<double>::infinity();
  std::size_t bi = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const double d = squared_distance(p, points_[i]);
    if (d < best) best = d, bi = i;
  }
  if (index) *index = bi;
  return best;
}

void BruteForceMap::visit_within(const Vec3& p, double r, Visitor& v) const {
  const double r2 = r * r;
  for (const auto& o : points_)
    if (squared_distance(p, o) < r2) v(o);
}

// ---- KD-tree
struct KdTreeMap::Index {
  CloudAdaptor adaptor;
  Tree tree;
  explicit Index(const std::vector<Vec3>* pts)
      : adaptor{pts}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {
    tree.buildIndex();
  }
};

KdTreeMap::KdTreeMap(std::vector<Vec3> points) : points_(std::move(points)) {
  check_obstacle_points(points_, "KdTreeMap");
  if (!points_.empty()) index_ = std::make_unique<Index>(&points_);
}
KdTreeMap::~KdTreeMap() = default;

bool KdTreeMap::any_closer_than(const Vec3& p, double r) const {
  if (!index_ || !(r > 0.0)) return false;
  AnyWithin rs{points_, p, r * r, pruning_radius2(r)};
  index_->tree.findNeighbors(rs, p.data(), nanoflann::SearchParams());
  return rs.found;
}

double KdTreeMap::nearest_squared(const Vec3& p, std::size_t* index) const {
  if (!index_) {
    if (index) *index = 0;
    return std::numeric_limits<double>::infinity();
  }
  std::size_t i = 0;
  double d2 = 0;
  nanoflann::KNNResultSet<double, std::size_t> rs(1);
  rs.init(&i, &d2);
  index_->tree.findNeighbors(rs, p.data(), nanoflann::SearchParams());
  if (index) *index = i;
  return squared_distance(p, points_[i]);
}

void KdTreeMap::visit_within(const Vec3& p, double r, Visitor& v) const {
  if (!index_ || !(r > 0.0)) return;
  VisitWithin<Visitor> rs{points_, p, r * r, pruning_radius2(r), v};
  index_->tree.findNeighbors(rs, p.data(), nanoflann::SearchParams());
}

}  // namespace omnidwa
