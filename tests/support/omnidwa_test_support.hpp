#pragma once
// Shared helpers for the tests: seeded random draws and a unique temp directory.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>

#include "omnidwa/geometry.hpp"
#include "omnidwa/global_path.hpp"

namespace omnidwa::test {

inline Vec3 random_vec(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return {u(rng), u(rng), u(rng)};
}

inline Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q;
}

//! A straight path along +x at z = 1.5 from x0 to x1, waypoints every 0.1 m, level orientation.
inline GlobalPath straight_path(double x0, double x1) {
  std::vector<Waypoint> w;
  const int n = static_cast<int>(std::lround((x1 - x0) / 0.1));
  for (int i = 0; i <= n; ++i) w.push_back({Vec3(x0 + 0.1 * i, 0, 1.5), Quat::Identity()});
  return GlobalPath(w);
}

//! A draw from U(lo, hi).
inline double uni(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
//! 10^U(lo_exp, hi_exp): log-uniform, for magnitudes spanning decades.
inline double log_uni(std::mt19937_64& rng, double lo_exp, double hi_exp) { return std::pow(10.0, uni(rng, lo_exp, hi_exp)); }
//! A uniformly random unit vector (a normalised 3D Gaussian).
inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 v(n(rng), n(rng), n(rng));
  return v.normalized();
}

//! "%.3e" of v (for RecordProperty).
inline std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", v);
  return b;
}
//! True if a and b are the same double bit for bit.
inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

//! A fresh, empty directory under the system temp dir, unique per call.
inline std::filesystem::path temp_dir(const std::string& tag) {
  static int counter = 0;
  std::random_device rd;
  auto p = std::filesystem::temp_directory_path() /
           ("omnidwa-test-" + tag + "-" + std::to_string(rd()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

//! A fresh directory under the system temp dir, removed (with its contents) on destruction.
class ScopedTempDir {
 public:
  ScopedTempDir() : path_(temp_dir("scoped")) {}
  ~ScopedTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScopedTempDir(const ScopedTempDir&) = delete;
  ScopedTempDir& operator=(const ScopedTempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace omnidwa::test
