#include "omnidwa/threat_memory.hpp"
#include "omnidwa/config/reactive_settings.hpp"

#include <algorithm>
#include <cmath>

#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/validation.hpp"

namespace omnidwa {

std::vector<std::string> ThreatMemoryParams::validate(const std::string& prefix) const {
  // prefix ends with '.', range_problems adds it.
  return config::range_problems(*this, prefix.empty() || prefix.back() != '.' ? prefix : prefix.substr(0, prefix.size() - 1));
}

ThreatMemory::ThreatMemory(ThreatMemoryParams params) : params_(params) {}

void ThreatMemory::update(double now_s, const std::vector<ThreatMessage>& reported, const Vec3& p_vehicle_W,
                          std::vector<ThreatMessage>& out) {
  out.clear();
  for (auto& e : entries_) e.reported = false;
  for (const ThreatMessage& m : reported) {
    out.push_back(m);
    if (m.id < 0 || !m.is_valid()) continue;
    auto it = std::lower_bound(entries_.begin(), entries_.end(), m.id,
                               [](const RememberedThreat& e, int id) { return e.last.id < id; });
    if (it == entries_.end() || it->last.id != m.id) it = entries_.insert(it, RememberedThreat{});
    it->last = m;
    it->last_reported_s = now_s;
    it->reported = true;
  }
  if (!std::isfinite(now_s) || !all_finite(p_vehicle_W)) return;
  const double box = params_.local_box_half_extent_m;
  std::size_t w = 0;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const RememberedThreat& e = entries_[i];
    const Vec3 c = predicted_position(e.last, now_s);
    const Vec3 d = (c - p_vehicle_W).cwiseAbs();
    if (!(d.maxCoeff() <= box)) {
      ++dropped_outside_;
      continue;
    }
    bool superseded = false;
    if (!e.reported)
      for (const ThreatMessage& m : reported) {
        if (m.id == e.last.id || !m.is_valid()) continue;
        const double r = m.radius_m + e.last.radius_m;
        if (squared_distance(predicted_position(m, now_s), c) < r * r) superseded = true;
      }
    if (superseded) {
      ++dropped_superseded_;
      continue;
    }
    if (w != i) entries_[w] = entries_[i];
    ++w;
  }
  entries_.resize(w);
  for (const auto& e : entries_)
    if (!e.reported) out.push_back(e.last);
}

bool ThreatMemory::seen_through(const ThreatMessage& m, const DepthFrame& frame, double stamp_s) const {
  const PinholeCamera& cam = frame.camera;
  const double R = m.radius_m + params_.volume_margin_m;
  const Vec3 c_C = frame.T_W_C.q_W_B.conjugate() * (predicted_position(m, stamp_s) - frame.T_W_C.p_W);
  if (!all_finite(c_C)) return false;
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300, z_far = 0.0;
  const double z_near_min = std::max(cam.min_range_m, 1e-9);
  for (int k = 0; k < 8; ++k) {
    const Vec3 q = c_C + Vec3((k & 1) ? R : -R, (k & 2) ? R : -R, (k & 4) ? R : -R);
    if (!(q.z() >= z_near_min)) return false;
    z_far = std::max(z_far, q.z());
    umin = std::min(umin, cam.u_of(q)), umax = std::max(umax, cam.u_of(q));
    vmin = std::min(vmin, cam.v_of(q)), vmax = std::max(vmax, cam.v_of(q));
  }
  const double need = z_far + params_.gone_margin_m;
  if (!(need < cam.max_range_m)) return false;
  // Pixel (u, v) covers [u - 1/2, u + 1/2): the rectangle of pixels the box touches.
  const double u0 = std::floor(umin + 0.5), u1 = std::floor(umax + 0.5);
  const double v0 = std::floor(vmin + 0.5), v1 = std::floor(vmax + 0.5);
  if (!(u0 >= 0.0 && v0 >= 0.0 && u1 <= cam.width_px - 1.0 && v1 <= cam.height_px - 1.0)) return false;
  return pyramid_.all_deeper_than(static_cast<int>(u0), static_cast<int>(v0), static_cast<int>(u1),
                                  static_cast<int>(v1), need);
}

std::size_t ThreatMemory::observe(const DepthFrame& frame, double stamp_s) {
  if (!std::isfinite(stamp_s) || !frame.valid()) return 0;
  bool any = false;
  for (const auto& e : entries_) any = any || !e.reported;
  if (!any) return 0;
  pyramid_.build(frame);
  std::size_t w = 0, gone = 0;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (!entries_[i].reported && seen_through(entries_[i].last, frame, stamp_s)) {
      ++gone;
      continue;
    }
    if (w != i) entries_[w] = entries_[i];
    ++w;
  }
  entries_.resize(w);
  dropped_gone_ += gone;
  return gone;
}

void ThreatMemory::volume_points(double now_s, double horizon_s, std::vector<Vec3>& out) const {
  if (!std::isfinite(now_s) || !std::isfinite(horizon_s) || horizon_s < 0.0) return;
  for (const auto& e : entries_) {
    const double R = e.last.radius_m + params_.volume_margin_m;
    if (!(R > 0.0)) continue;
    const double travel = e.last.v_W.norm() * horizon_s;
    // Budget (issue #15, found by fuzz_cloud_threat): at most kMaxVolumePoints per threat; a
    // larger volume (a huge radius or travel) is drawn with a coarser spacing, never overflows.
    constexpr double kMaxVolumePoints = 2e5;
    if (!std::isfinite(travel) || !std::isfinite(R * R)) continue;
    double s = params_.point_spacing_m;
    if (!(s > 0.0) || !std::isfinite(s)) return;
    while ((travel / s + 1.0) * std::max(8.0, 4.0 * kPi * R * R / (s * s)) > kMaxVolumePoints) s *= 1.5;
    const int n = std::max(0, static_cast<int>(std::ceil(travel / s - 1e-9)));  // n + 1 centres
    const int m = std::max(8, static_cast<int>(std::ceil(4.0 * kPi * R * R / (s * s))));
    const double golden = kPi * (3.0 - std::sqrt(5.0));
    auto centre = [&](int j) { return predicted_position(e.last, now_s + (n > 0 ? horizon_s * j / n : 0.0)); };
    const double inside2 = R * R * (1.0 - 1e-9);
    for (int j = 0; j <= n; ++j) {
      const Vec3 c = centre(j);
      for (int k = 0; k < m; ++k) {
        // Fibonacci lattice on the unit sphere.
        const double z = 1.0 - (2.0 * k + 1.0) / m;
        const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
        const double phi = golden * k;
        const Vec3 q = c + R * Vec3(r * std::cos(phi), r * std::sin(phi), z);
        if (j > 0 && squared_distance(q, centre(j - 1)) < inside2) continue;
        if (j < n && squared_distance(q, centre(j + 1)) < inside2) continue;
        out.push_back(q);
      }
    }
  }
}

}  // namespace omnidwa
