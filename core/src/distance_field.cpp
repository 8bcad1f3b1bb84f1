#include "omnidwa/distance_field.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "omnidwa/vehicle.hpp"

namespace omnidwa {
namespace {

constexpr double kInf = 1e20;  // 'no obstacle' in the transform (finite: no inf - inf)

// Felzenszwalb & Huttenlocher (2012), 1-D squared distance transform of f (n samples) into d,
// with v (n ints) and z (n+1 doubles) as scratch: d(q) = min_p ((q - p)^2 + f(p)).
void edt_1d(const double* f, int n, double* d, int* v, double* z) {
  auto intersect = [&](int q, int p) { return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * q - 2.0 * p); };
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = intersect(q, v[k]);
    while (s <= z[k]) s = intersect(q, v[--k]);  // terminates: z[0] = -inf
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

std::vector<std::string> DistanceFieldParams::validate() const {
  std::vector<std::string> p;
  if (!std::isfinite(cell_m) || cell_m <= 0.0) p.push_back("distance_field.cell_m must be finite and > 0, got " + std::to_string(cell_m));
  if (!std::isfinite(half_extent_m) || half_extent_m <= 0.0)
    p.push_back("distance_field.half_extent_m must be finite and > 0, got " + std::to_string(half_extent_m));
  else if (half_extent_m / cell_m > 1000.0)
    p.push_back("distance_field: half_extent_m / cell_m must be <= 1000, got " + std::to_string(half_extent_m / cell_m));
  return p;
}

DistanceField::DistanceField(const std::vector<Vec3>& points, const Vec3& center, const DistanceFieldParams& params)
    : center_(center), cell_(params.cell_m), inv_cell_(1.0 / params.cell_m) {
  throw_if_invalid(params.validate(), "DistanceField");
  const int n = static_cast<int>(std::ceil(2.0 * params.half_extent_m / cell_));
  nx_ = ny_ = nz_ = n;
  lo_ = center - Vec3::Constant(0.5 * n * cell_);
  const std::size_t cells = static_cast<std::size_t>(n) * n * n;
  std::vector<double> g(cells, kInf);
  for (const auto& o : points) {
    const Vec3 f = (o - lo_) * inv_cell_;
    if (!(f.array() >= 0.0).all() || !(f.array() < n).all())
      throw std::invalid_argument("DistanceField: obstacle point outside the field's box");
    const int ix = static_cast<int>(f.x()), iy = static_cast<int>(f.y()), iz = static_cast<int>(f.z());
    g[(static_cast<std::size_t>(iz) * n + iy) * n + ix] = 0.0;
    const Vec3 c = lo_ + cell_ * Vec3(ix + 0.5, iy + 0.5, iz + 0.5);
    point_offset_ = std::max(point_offset_, (o - c).norm());
  }
  // Rounding of the bounds themselves: cover it with a tiny absolute slack.
  point_offset_ += 1e-9;
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  auto pass = [&](std::size_t stride, std::size_t outer_a, std::size_t stride_a, std::size_t outer_b, std::size_t stride_b) {
    for (std::size_t a = 0; a < outer_a; ++a)
      for (std::size_t b = 0; b < outer_b; ++b) {
        const std::size_t base = a * stride_a + b * stride_b;
        for (int i = 0; i < n; ++i) f[i] = g[base + i * stride];
        edt_1d(f.data(), n, d.data(), v.data(), z.data());
        for (int i = 0; i < n; ++i) g[base + i * stride] = d[i];
      }
  };
  const std::size_t sn = n, sn2 = sn * n;
  pass(1, sn, sn2, sn, sn);    // along x
  pass(sn, sn, sn2, sn, 1);    // along y
  pass(sn2, sn, sn, sn, 1);    // along z
  dist_.resize(cells);
  for (std::size_t i = 0; i < cells; ++i)
    dist_[i] = g[i] >= 0.5 * kInf ? 1e30f : static_cast<float>(std::sqrt(g[i]) * cell_);
  // float rounding of D: relative 6e-8, absolute < 1e-6 for D < 16 m; fold it into the slack.
  point_offset_ += 1e-6;
}

FieldBackedMap::FieldBackedMap(std::vector<Vec3> points, const Vec3& center, const DistanceFieldParams& params)
    : exact_(points), field_(exact_.points(), center, params) {}

int FieldBackedMap::classify(const Vec3& p, double r) const {
  double lo, hi;
  if (field_.bounds(p, &lo, &hi)) {
    if (lo >= r) return 0;
    if (hi < r) return 1;
  }
  return 2;
}

void FieldBackedMap::visit_within(const Vec3& p, double r, Visitor& v) const { exact_.for_each_within(p, r, [&](const Vec3& o) { v(o); }); }

}  // namespace omnidwa
