#include "omnidwa/distance_field.hpp"
#include "omnidwa/validation.hpp"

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
    : center_(center), cell_(params.cell_m), inv_cell_(1.0 / params.cell_m), clip_(params.clip_to_box) {
  throw_if_invalid(params.validate(), "DistanceField");
  if (!all_finite(center) || center.cwiseAbs().maxCoeff() > kMaxObstacleCoordinate_m)
    throw std::invalid_argument("DistanceField: centre " + format_vec(center) + " is not finite or beyond 1e9 m");
  const int n = static_cast<int>(std::ceil(2.0 * params.half_extent_m / cell_));
  nx_ = ny_ = nz_ = n;
  lo_ = center - Vec3::Constant(0.5 * n * cell_);
  const std::size_t cells = static_cast<std::size_t>(n) * n * n;
  // Squared distances in cell units are integers below 3 n^2 <= 3e6 < 2^24: exact in float.
  constexpr float kInfF = static_cast<float>(kInf);
  std::vector<float> g(cells, kInfF);
  for (const auto& o : points) {
    const Vec3 f = (o - lo_) * inv_cell_;
    if (!(f.array() >= 0.0).all() || !(f.array() < n).all()) {
      if (params.clip_to_box) continue;  // left out; bounds() accounts for it
      throw std::invalid_argument("DistanceField: obstacle point outside the field's box");
    }
    const int ix = static_cast<int>(f.x()), iy = static_cast<int>(f.y()), iz = static_cast<int>(f.z());
    g[(static_cast<std::size_t>(iz) * n + iy) * n + ix] = 0.0f;
    const Vec3 c = lo_ + cell_ * Vec3(ix + 0.5, iy + 0.5, iz + 0.5);
    point_offset_ = std::max(point_offset_, (o - c).norm());
  }
  // Rounding of the bounds themselves: cover it with a tiny absolute slack.
  point_offset_ += 1e-9;
  // Lines are copied out in batches of kBatch neighbours (adjacent in memory for the strided
  // y and z passes), transformed one by one, and written back: cache-friendly, same values.
  constexpr int kBatch = 16;
  std::vector<double> f(static_cast<std::size_t>(n) * kBatch), d(n), z(n + 1);
  std::vector<int> v(n);
  std::vector<char> any(kBatch);
  auto pass = [&](std::size_t stride, std::size_t outer_a, std::size_t stride_a, std::size_t outer_b, std::size_t stride_b) {
    for (std::size_t a = 0; a < outer_a; ++a)
      for (std::size_t b0 = 0; b0 < outer_b; b0 += kBatch) {
        const int nb = static_cast<int>(std::min<std::size_t>(kBatch, outer_b - b0));
        const std::size_t base0 = a * stride_a + b0 * stride_b;
        std::fill(any.begin(), any.end(), 0);
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < nb; ++j) {
            const float x = g[base0 + j * stride_b + i * stride];
            const double fx = x >= kInfF ? kInf : x;
            f[static_cast<std::size_t>(j) * n + i] = fx;
            any[j] |= fx < kInf;
          }
        for (int j = 0; j < nb; ++j) {
          if (!any[j]) continue;  // an empty line stays empty: the transform of all-inf is all-inf
          edt_1d(f.data() + static_cast<std::size_t>(j) * n, n, d.data(), v.data(), z.data());
          std::copy(d.begin(), d.end(), f.begin() + static_cast<std::ptrdiff_t>(j) * n);
        }
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < nb; ++j) {
            if (!any[j]) continue;
            const double dv = f[static_cast<std::size_t>(j) * n + i];
            g[base0 + j * stride_b + i * stride] = dv >= kInf ? kInfF : static_cast<float>(dv);
          }
      }
  };
  const std::size_t sn = n, sn2 = sn * n;
  pass(1, sn2, sn, 1, 0);      // along x: one line per (y, z), contiguous already
  pass(sn, sn, sn2, sn, 1);    // along y: lines at x, x+1, ... are neighbours
  pass(sn2, sn, sn, sn, 1);    // along z
  // In place: squared cell distances -> metres.
  for (std::size_t i = 0; i < cells; ++i)
    g[i] = g[i] >= 0.5f * kInfF ? 1e30f : static_cast<float>(std::sqrt(static_cast<double>(g[i])) * cell_);
  dist_ = std::move(g);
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
