#include "omnidwa/global/path_densify.hpp"

#include <cmath>
#include <stdexcept>

namespace omnidwa::global {

std::vector<Waypoint> densify(const std::vector<Pose>& poses, double spacing_m) {
  if (!(spacing_m > 0)) throw std::invalid_argument("densify: spacing_m must be > 0");
  if (poses.empty()) throw std::invalid_argument("densify: no poses");
  std::vector<Waypoint> out{{poses.front().p_W, poses.front().q_W_B}};
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const double len = (poses[i].p_W - poses[i - 1].p_W).norm();
    if (len < 1e-9 && poses[i].q_W_B.angularDistance(poses[i - 1].q_W_B) < 1e-9) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing_m - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      const Pose T = interpolate(poses[i - 1], poses[i], static_cast<double>(k) / n);
      out.push_back({T.p_W, T.q_W_B});
    }
  }
  return out;
}

bool dense_path_valid(const std::vector<Waypoint>& w, const PoseValidity& v, double res_m) {
  if (w.empty() || !v.valid({w.front().p_W, w.front().q_W_B})) return false;
  for (std::size_t i = 1; i < w.size(); ++i)
    if (!v.motion_valid({w[i - 1].p_W, w[i - 1].q_W_B}, {w[i].p_W, w[i].q_W_B}, res_m)) return false;
  return true;
}

}  // namespace omnidwa::global
