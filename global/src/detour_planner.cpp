#include "omnidwa/global/detour_planner.hpp"

#include <cmath>
#include <cstdio>

#include "omnidwa/collision.hpp"
#include "omnidwa/global/pose_validity.hpp"

namespace omnidwa::global {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

DetourPlanner::DetourPlanner(VehicleModel vehicle, GlobalPlannerParams base) : vehicle_(std::move(vehicle)), base_(base) {}

RecoveryResult DetourPlanner::plan_detour(const RecoveryRequest& rq) {
  RecoveryResult out;
  ++calls_;
  if (rq.path == nullptr || rq.path->empty() || rq.static_map == nullptr || rq.params == nullptr) {
    out.reason = "no path or map to plan against";
    return out;
  }
  const GlobalPath& path = *rq.path;
  const RecoveryParams& P = *rq.params;
  const double scale = rq.attempt + 1.0;
  PoseValidity validity(vehicle_, rq.static_map, rq.unknown, P.unknown_margin_m);
  validity.ramp_margin_from(level_pose(rq.T_W_B));

  // Rejoin point: the first valid level pose at or beyond s + ahead.
  double s = std::min(path.length(), rq.stalled_at_m + P.rejoin_ahead_m * scale);
  Pose rejoin;
  bool found = false;
  for (; s <= path.length() + 1e-9; s += 0.1) {
    const Waypoint w = path.at_arc_length(std::min(s, path.length()));
    rejoin = level_pose({w.p_W, w.q_W_B});
    if (validity.valid(rejoin)) {
      found = true;
      break;
    }
  }
  if (!found) {
    out.reason = "no free rejoin point on the path from s=" + num(rq.stalled_at_m + P.rejoin_ahead_m * scale) + " m to the goal";
    return out;
  }
  s = std::min(s, path.length());

  GlobalPlannerParams gp = base_;
  gp.iterations = P.iterations;
  gp.time_s = P.time_budget_s;
  gp.unknown_margin_m = P.unknown_margin_m;
  gp.goal_yaw = rq.unknown != nullptr;  // O_u on: keep looking the way the mission goes
  gp.seed = base_.seed * 1000003ull + static_cast<std::uint64_t>(calls_);
  Vec3 lo = rq.T_W_B.p_W.cwiseMin(rejoin.p_W), hi = rq.T_W_B.p_W.cwiseMax(rejoin.p_W);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double a = path.arc_length_at(i);
    if (a >= rq.stalled_at_m && a <= s) lo = lo.cwiseMin(path.waypoints()[i].p_W), hi = hi.cwiseMax(path.waypoints()[i].p_W);
  }
  const double margin = P.search_margin_m * scale;
  gp.bounds_lo_W = lo - Vec3::Constant(margin);
  gp.bounds_hi_W = hi + Vec3::Constant(margin);

  const PathPlanResult r = plan_path(vehicle_, *rq.static_map, rq.unknown, rq.T_W_B, rejoin, gp);
  if (!r.ok()) {
    out.reason = "rejoin s=" + num(s) + " m, box +-" + num(margin) + " m: " + std::string(to_string(r.status)) + ": " + r.message;
    return out;
  }
  out.detour = r.waypoints;
  out.rejoin_arc_m = s;
  // What the camera saw of it (O_u on).
  double len = 0.0, seen = 0.0;
  bool all_seen = true;
  const double reach = CollisionChecker(vehicle_).reach_radius();
  const double margin_obs = vehicle_.bounding_sphere().radius_m + vehicle_.inflation_m;
  for (std::size_t i = 1; i < out.detour.size(); ++i) {
    len += (out.detour[i].p_W - out.detour[i - 1].p_W).norm();
    if (!all_seen || rq.observed == nullptr) continue;
    const Vec3& p = out.detour[i].p_W;
    if ((p - rq.T_W_B.p_W).norm() <= reach || rq.observed->observed_free(p, margin_obs)) seen = len;
    else all_seen = false;
  }
  out.observed_m = rq.observed == nullptr ? len : seen;
  if (rq.observed != nullptr && out.observed_m + 1e-9 < std::min(P.min_observed_m, len)) {
    out.reason = "rejoin s=" + num(s) + " m: the camera has seen only " + num(out.observed_m) + " m of the " + num(len) +
                 " m detour free (needs " + num(P.min_observed_m) + " m)";
    out.detour.clear();
    return out;
  }
  out.ok = true;
  out.reason = std::string(to_string(gp.planner)) + " " + num(len) + " m to s=" + num(s) + " m (box +-" + num(margin) +
               " m, " + std::to_string(r.iterations) + " iterations, " + num(r.time_s) + " s" +
               (rq.observed ? ", seen " + num(out.observed_m) + " m" : "") + ")";
  return out;
}

}  // namespace omnidwa::global
