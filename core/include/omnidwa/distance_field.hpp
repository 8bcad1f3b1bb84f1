#pragma once
// Distance-field backend (performance, beyond the paper): an exact Euclidean distance
// transform (Felzenszwalb-Huttenlocher) of the obstacle points' cells over a box, used to
// DECIDE eq. 1 queries with one array lookup wherever the discretisation allows, and to defer
// to the exact KD-tree where it does not. Answers are identical to the exact backend's.
//
// Bounds: a point set P lies in the box; cell c (centre x_c) holds D_c, the distance between
// x_c and the nearest occupied cell centre. With e_P = max over P of |o - x_cell(o)| (each
// point's offset from its own cell centre), the true distance d(x_c) to P satisfies
// |d(x_c) - D_c| <= e_P, and d is 1-Lipschitz, so for a query p in cell c:
//   D_c - e_P - |p - x_c|  <=  d(p)  <=  D_c + e_P + |p - x_c|.
// any_closer_than(p, r): false if the lower bound >= r, true if the upper bound < r, else
// the exact query decides. Outside the box: the exact query.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "omnidwa/obstacle_map.hpp"

namespace omnidwa {

struct DistanceFieldParams {
  double cell_m = 0.05;         //!< grid cell edge [m]
  double half_extent_m = 4.0;   //!< the box is centre +- this on every axis
  //! false: every point must lie in the box (std::invalid_argument otherwise). true: points
  //! outside are allowed and left out of the transform; a point outside is at least as far from
  //! a query p as the box's boundary, so the lower bound becomes min(D_c - e_P - |p - x_c|,
  //! distance from p to the boundary), and the upper bound (from the points inside) stays valid.
  bool clip_to_box = false;
  std::vector<std::string> validate() const;
};

class DistanceField {
 public:
  //! Exact EDT of the cells holding `points` over the box centre +- half_extent. Points
  //! outside the box are rejected (std::invalid_argument): the field must see all of them.
  //! Allocates (nx ny nz floats); O(cells).
  DistanceField(const std::vector<Vec3>& points, const Vec3& center_W, const DistanceFieldParams& params);

  //! Lower and upper bounds on the distance from p to the point set; false if p is outside.
  //! No allocation, thread-safe.
  bool bounds(const Vec3& p_W, double* lower, double* upper) const {
    const double fx = (p_W.x() - lo_.x()) * inv_cell_, fy = (p_W.y() - lo_.y()) * inv_cell_,
                 fz = (p_W.z() - lo_.z()) * inv_cell_;
    if (!(fx >= 0.0 && fy >= 0.0 && fz >= 0.0 && fx < nx_ && fy < ny_ && fz < nz_)) return false;
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
    const double dx = (fx - ix - 0.5) * cell_, dy = (fy - iy - 0.5) * cell_, dz = (fz - iz - 0.5) * cell_;
    const double off = std::sqrt(dx * dx + dy * dy + dz * dz) + point_offset_;
    const double D = dist_[(static_cast<std::size_t>(iz) * ny_ + iy) * nx_ + ix];
    *lower = D - off;
    *upper = D + off;
    if (clip_) {
      const double edge = std::min({fx, fy, fz, nx_ - fx, ny_ - fy, nz_ - fz}) * cell_ - 1e-9;
      *lower = std::min(*lower, edge);
    }
    return true;
  }

  const Vec3& center_W() const { return center_; }
  double cell_m() const { return cell_; }
  double point_offset_m() const { return point_offset_; }  //!< e_P
  std::size_t cells() const { return dist_.size(); }
  int nx() const { return nx_; }

 private:
  Vec3 center_, lo_;
  double cell_, inv_cell_, point_offset_ = 0.0;
  int nx_, ny_, nz_;
  bool clip_ = false;
  std::vector<float> dist_;  // metres; +inf-like (1e30) when there are no points
};

//! A DistanceQuery that answers any_closer_than through a DistanceField and defers to an
//! exact backend built from the SAME points wherever the field cannot decide (and for every
//! other query). Decisions are identical to the exact backend's.
class FieldBackedMap final : public DistanceQuery {
 public:
  //! Throws std::invalid_argument for a non-finite point (KdTreeMap), centre or params.
  FieldBackedMap(std::vector<Vec3> points, const Vec3& center_W, const DistanceFieldParams& params);
  bool any_closer_than(const Vec3& p_W, double r_m) const override {
    double lo, hi;
    if (field_.bounds(p_W, &lo, &hi)) {
      if (lo >= r_m) return false;
      if (hi < r_m) return true;
    }
    return exact_.any_closer_than(p_W, r_m);
  }
  double nearest_squared(const Vec3& p_W, std::size_t* index = nullptr) const override {
    return exact_.nearest_squared(p_W, index);
  }
  std::size_t size() const override { return exact_.size(); }
  const std::vector<Vec3>& points() const override { return exact_.points(); }
  //! The field's lower bound (one lookup) inside the box, clamped at 0; the exact distance outside.
  double distance_lower_bound(const Vec3& p_W) const override {
    double lo, hi;
    if (exact_.size() > 0 && field_.bounds(p_W, &lo, &hi)) return std::max(0.0, lo);
    return std::sqrt(exact_.nearest_squared(p_W));
  }
  //! 0 = decided by the field as clear, 1 = decided as colliding, 2 = needs the exact query.
  int classify(const Vec3& p_W, double r_m) const;
  const DistanceField& field() const { return field_; }
  const KdTreeMap& exact() const { return exact_; }

 protected:
  void visit_within(const Vec3& p_W, double r_m, Visitor& v) const override;

 private:
  KdTreeMap exact_;
  DistanceField field_;
};

}  // namespace omnidwa
