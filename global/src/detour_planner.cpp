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
  // The search is over level poses. Its start: the stalled pose's level pose, or (a tilted
  // vehicle wedged between obstacles, whose level pose collides, or from which no motion is
  // free) the nearest level pose within 0.5 m, yaw within 45 deg, that the vehicle reaches from
  // its true pose by a straight motion valid by eq. 1 with the bare spheres (the DWA's margin
  // recovery may have left it inside either inflation margin). Preferred: a start clear of both inflations and of the detour's margin from O_u
  // (out of the wedge); else the nearest reachable one. The detour's margin applies from there.
  const Pose actual = rq.T_W_B;
  const double res_m = base_.motion_resolution_m > 0 ? base_.motion_resolution_m : vehicle_.inflation_m;
  // The leaving motion is checked with the bare spheres (eq. 1 without the inflation margin, the
  // floor the DWA's margin recovery also keeps): levelling a tilted vehicle swings its outer
  // spheres, which may pass closer to an obstacle than the inflation allows but never into it.
  VehicleModel bare = vehicle_;
  bare.inflation_m = 0.0;
  const PoseValidity leave(bare, rq.static_map, rq.unknown, 0.0);
  const PoseValidity clear(vehicle_, rq.static_map, rq.unknown, P.unknown_margin_m);
  const Pose level = level_pose(actual);
  Pose start = level;
  bool start_ok = false;
  for (int pass = 0; pass < 2 && !start_ok; ++pass)
    for (double r = 0.0; !start_ok && r <= 0.5 + 1e-9; r += 0.05)
      for (double dyaw_deg : {0.0, 20.0, -20.0, 45.0, -45.0})
        for (int dx = -1; dx <= 1 && !start_ok; ++dx)
          for (int dy = -1; dy <= 1 && !start_ok; ++dy)
            for (int dz = -1; dz <= 1 && !start_ok; ++dz) {
              if ((dx == 0 && dy == 0 && dz == 0) != (r == 0.0)) continue;
              const Quat q = Quat(Eigen::AngleAxisd(dyaw_deg * kPi / 180.0, Vec3::UnitZ())) * level.q_W_B;
              const Vec3 off = r == 0.0 ? Vec3::Zero() : Vec3(r * Vec3(dx, dy, dz).normalized());
              const Pose c{level.p_W + off, q.normalized()};
              if ((pass == 0 ? clear.valid(c) : leave.valid(c)) && leave.motion_valid(actual, c, res_m)) start = c, start_ok = true;
            }
  if (!start_ok) {
    const auto c = leave.first_contact(level);
    out.reason = "no level pose within 0.5 m of the stalled pose reachable from it" + (c ? " (level pose: " + c->text() + ")" : std::string());
    return out;
  }
  // One search: from `from` (its margins ramped as described) to the first free rejoin point.
  GlobalPlannerParams gp = base_;
  switch (P.planner) {
    case DetourSearch::RrtConnect: gp.planner = PlannerKind::RrtConnect; break;
    case DetourSearch::BitStar: gp.planner = PlannerKind::BitStar; break;
    case DetourSearch::RrtStar: gp.planner = PlannerKind::RrtStar; break;
    case DetourSearch::InformedRrtStar: gp.planner = PlannerKind::InformedRrtStar; break;
  }
  gp.iterations = P.iterations;
  gp.time_s = P.time_budget_s;
  gp.unknown_margin_m = P.unknown_margin_m;
  gp.unknown_margin_ramp_per_m = P.unknown_margin_ramp_per_m;
  gp.margin_hold_m = P.margin_hold_m;
  gp.admit_start_in_inflation = true;  // ramps from the search's start, as `validity` below
  // O_u on: keep looking the way the mission goes, from the start on (no blend from the current
  // yaw: a detour re-planned from a yaw the face term turned would otherwise carry that yaw on,
  // turn the facing rule's "ahead" axis towards the obstacle beside, and the face term further).
  gp.goal_yaw = rq.unknown != nullptr;
  if (gp.goal_yaw) gp.blend_m = 0.0;
  const double margin = P.search_margin_m * scale;
  struct Search {
    PathPlanResult r;
    double s = 0.0;
    std::string why;
  };
  int searches = 0;
  const auto search = [&](const Pose& from) {
    Search out;
    PoseValidity validity(vehicle_, rq.static_map, rq.unknown, P.unknown_margin_m);
    validity.ramp_margin_from(from, P.unknown_margin_ramp_per_m, true, P.margin_hold_m);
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
      out.why = "no free rejoin point on the path from s=" + num(rq.stalled_at_m + P.rejoin_ahead_m * scale) + " m to the goal";
      return out;
    }
    out.s = s = std::min(s, path.length());
    GlobalPlannerParams g = gp;
    g.seed = base_.seed * 1000003ull + static_cast<std::uint64_t>(calls_) + 7919ull * static_cast<std::uint64_t>(searches++);
    Vec3 lo = from.p_W.cwiseMin(rejoin.p_W), hi = from.p_W.cwiseMax(rejoin.p_W);
    for (std::size_t i = 0; i < path.size(); ++i) {
      const double a = path.arc_length_at(i);
      if (a >= rq.stalled_at_m && a <= s) lo = lo.cwiseMin(path.waypoints()[i].p_W), hi = hi.cwiseMax(path.waypoints()[i].p_W);
    }
    g.bounds_lo_W = lo - Vec3::Constant(margin);
    g.bounds_hi_W = hi + Vec3::Constant(margin);
    out.r = plan_path(vehicle_, *rq.static_map, rq.unknown, from, rejoin, g);
    if (!out.r.ok())
      out.why = "rejoin s=" + num(s) + " m, box +-" + num(margin) + " m: " + std::string(to_string(out.r.status)) + ": " + out.r.message;
    return out;
  };

  Search found = search(start);
  std::vector<Pose> lead;  // flown before the search's path: the way to its start
  std::string retreat_note;
  if (!found.r.ok() && rq.trail != nullptr && !rq.trail->empty() && P.retreat_max_m > 0.0) {
    // Retreat: back along the flown poses (each step re-checked with the bare spheres against
    // today's maps, O_u may have grown since) to the first whose level pose is clear of every
    // margin, at least 0.3 m back; search from there; if that fails, once more 1 m farther back.
    const std::vector<Pose>& trail = *rq.trail;
    std::vector<Pose> back;
    Pose prev = actual;
    double back_m = 0.0, tried_at_m = -1.0;
    std::string why_retreat = "no pose of the flown trail within " + num(P.retreat_max_m) + " m clear of the margins";
    int tries = 0;
    for (std::size_t i = trail.size(); i-- > 0 && tries < 2;) {
      const Pose& T = trail[i];
      back_m += (T.p_W - prev.p_W).norm();
      if (back_m > P.retreat_max_m + 1e-9) break;
      if (!leave.motion_valid(prev, T, res_m)) {
        why_retreat = "the flown trail is no longer free " + num(back_m) + " m back";
        break;
      }
      back.push_back(T);
      prev = T;
      if (back_m < 0.3 || (tried_at_m >= 0.0 && back_m < tried_at_m + 1.0)) continue;
      const Pose L = level_pose(T);
      if (!clear.valid(L) || !leave.motion_valid(T, L, res_m)) continue;
      ++tries;
      tried_at_m = back_m;
      Search s2 = search(L);
      if (s2.r.ok()) {
        found = std::move(s2);
        lead = back;
        lead.back() = L;
        retreat_note = "retreat " + num(back_m) + " m along the flown poses, then ";
        break;
      }
      why_retreat = "after a retreat of " + num(back_m) + " m: " + s2.why;
    }
    if (!found.r.ok()) found.why += "; " + why_retreat;
  }
  if (!found.r.ok()) {
    out.reason = found.why;
    return out;
  }
  const PathPlanResult& r = found.r;
  const double s = found.s;
  // From the true pose to the level start (checked above), or back along the trail, then the
  // planned path.
  std::size_t lead_end = 0;  // detour waypoints flown before (seen: the vehicle was there)
  if (!lead.empty()) {
    out.detour.push_back({actual.p_W, actual.q_W_B});
    for (std::size_t i = 0; i + 1 < lead.size(); ++i) out.detour.push_back({lead[i].p_W, lead[i].q_W_B});
    lead_end = out.detour.size();
  } else if ((start.p_W - actual.p_W).norm() > 1e-9 || start.q_W_B.angularDistance(actual.q_W_B) > 1e-9) {
    const int n = std::max(1, static_cast<int>(std::ceil((start.p_W - actual.p_W).norm() / gp.spacing_m)));
    for (int i = 0; i < n; ++i) {
      const Pose T = interpolate(actual, start, static_cast<double>(i) / n);
      out.detour.push_back({T.p_W, T.q_W_B});
    }
  }
  out.detour.insert(out.detour.end(), r.waypoints.begin(), r.waypoints.end());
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
    if (i < lead_end || (p - actual.p_W).norm() <= reach || rq.observed->observed_free(p, margin_obs)) seen = len;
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
  out.reason = retreat_note + std::string(to_string(gp.planner)) + " " + num(len) + " m to s=" + num(s) + " m (box +-" + num(margin) +
               " m, " + std::to_string(r.iterations) + " iterations, " + num(r.time_s) + " s" +
               (rq.observed ? ", seen " + num(out.observed_m) + " m" : "") + ")";
  return out;
}

}  // namespace omnidwa::global
