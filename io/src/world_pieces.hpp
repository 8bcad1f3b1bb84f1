#pragma once
// Private to io's world generators (worlds.cpp: the paper's worlds; suite_worlds.cpp: the
// safety and escape suites' worlds): parameter problems, boxes from corners, the floor slab.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "omnidwa/io/worlds.hpp"

namespace omnidwa::io::world_detail {


// Pieces thinner than this are skipped (e.g. the corner fillers of an axis-aligned slot).
inline constexpr double kMinPiece_m = 1e-9;

class Problems {
 public:
  void positive(const char* name, double v) {
    if (!(std::isfinite(v) && v > 0.0)) add(name, v, "must be finite and > 0");
  }
  void finite(const char* name, double v) {
    if (!std::isfinite(v)) add(name, v, "must be finite");
  }
  void add(const std::string& name, double v, const std::string& why) {
    std::ostringstream ss;
    ss << name << " = " << v << " " << why;
    list.push_back(ss.str());
  }
  void note(std::string s) { list.push_back(std::move(s)); }
  std::vector<std::string> list;
};

inline void check_floor(Problems& pr, const FloorParams& f) {
  if (!f.enabled) return;
  pr.finite("floor.x_min_m", f.x_min_m);
  pr.finite("floor.x_max_m", f.x_max_m);
  if (std::isfinite(f.x_min_m) && std::isfinite(f.x_max_m) && !(f.x_max_m > f.x_min_m))
    pr.add("floor.x_max_m", f.x_max_m, "must be > floor.x_min_m");
  pr.positive("floor.half_width_m", f.half_width_m);
  pr.positive("floor.thickness_m", f.thickness_m);
}

inline void throw_if(const std::vector<std::string>& problems, const char* what) {
  if (problems.empty()) return;
  std::string msg = std::string(what) + ": ";
  for (std::size_t i = 0; i < problems.size(); ++i) msg += (i ? "; " : "") + problems[i];
  throw std::invalid_argument(msg);
}

// Axis-aligned box from its min and max corners.
inline BoxPiece aabb(const Vec3& lo, const Vec3& hi) { return {0.5 * (lo + hi), hi - lo, Quat::Identity()}; }

inline void add_floor(std::vector<BoxPiece>& out, const FloorParams& f) {
  if (!f.enabled) return;
  out.push_back(aabb(Vec3(f.x_min_m, -f.half_width_m, -f.thickness_m), Vec3(f.x_max_m, f.half_width_m, 0.0)));
}

inline void add_if_solid(std::vector<BoxPiece>& out, const BoxPiece& b) {
  if (b.size.minCoeff() > kMinPiece_m) out.push_back(b);
}

}  // namespace omnidwa::io::world_detail
