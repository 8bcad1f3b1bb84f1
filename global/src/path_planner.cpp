#include "omnidwa/global/path_planner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include "omnidwa/global/path_densify.hpp"
#include "omnidwa/global/pose_validity.hpp"
#include "omnidwa/validation.hpp"

namespace omnidwa::global {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

std::string vec_text(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", v.x(), v.y(), v.z());
  return buf;
}

double yaw_of(const Quat& q) {
  const Vec3 x = q * Vec3::UnitX();
  if (std::hypot(x.x(), x.y()) < 1e-9) return 0.0;  // body x vertical: yaw undefined, 0
  return std::atan2(x.y(), x.x());
}

Quat yaw_quat(double yaw) { return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())); }

// Uniform / near / Gaussian samples over the box and yaw from a generator of our own, so that
// a seed gives the same samples whatever else OMPL's global RNG has been asked for.
class SeededSampler final : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint64_t seed, Vec3 lo, Vec3 hi, double yaw_w, std::uint64_t* draws)
      : ob::StateSampler(space), gen_(seed), lo_(lo), hi_(hi), yaw_w_(yaw_w), draws_(draws) {}
  void sampleUniform(ob::State* s) override {
    ++*draws_;
    double* r = pos(s);
    for (int i = 0; i < 3; ++i) r[i] = uniform(lo_[i], hi_[i]);
    yaw(s) = uniform(-kPi, kPi);
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double d) override {
    double* r = pos(s);
    const double* n = pos(const_cast<ob::State*>(near));
    for (int i = 0; i < 3; ++i) r[i] = std::clamp(uniform(n[i] - d, n[i] + d), lo_[i], hi_[i]);
    yaw(s) = wrap(yaw(const_cast<ob::State*>(near)) + uniform(-d, d) / yaw_w_);
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double sd) override {
    std::normal_distribution<double> n01(0.0, 1.0);
    double* r = pos(s);
    const double* m = pos(const_cast<ob::State*>(mean));
    for (int i = 0; i < 3; ++i) r[i] = std::clamp(m[i] + sd * n01(gen_), lo_[i], hi_[i]);
    yaw(s) = wrap(yaw(const_cast<ob::State*>(mean)) + sd / yaw_w_ * n01(gen_));
  }

 private:
  static double* pos(ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(0)->values;
  }
  static double& yaw(ob::State* s) { return s->as<ob::CompoundState>()->as<ob::SO2StateSpace::StateType>(1)->value; }
  static double wrap(double a) { return std::remainder(a, 2.0 * kPi); }
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen_); }
  std::mt19937_64 gen_;
  Vec3 lo_, hi_;
  double yaw_w_;
  std::uint64_t* draws_;  // the space's count of uniform draws (RRT-Connect's iterations)
};

// R^3 x SO(2) whose default sampler is seeded: every sampler it hands out (the planners', the
// informed samplers' base samplers) gets seed + a running count, in the deterministic order in
// which one planner run asks for them.
class PoseYawSpace final : public ob::CompoundStateSpace {
 public:
  PoseYawSpace(const Vec3& lo, const Vec3& hi, double yaw_w, std::uint64_t seed) : lo_(lo), hi_(hi), yaw_w_(yaw_w), seed_(seed) {
    auto r3 = std::make_shared<ob::RealVectorStateSpace>(3);
    ob::RealVectorBounds b(3);
    for (int i = 0; i < 3; ++i) b.setLow(i, lo[i]), b.setHigh(i, hi[i]);
    r3->setBounds(b);
    addSubspace(r3, 1.0);
    addSubspace(std::make_shared<ob::SO2StateSpace>(), yaw_w);
    lock();
    setName("R3xSO2");
  }
  ob::StateSamplerPtr allocDefaultStateSampler() const override {
    return std::make_shared<SeededSampler>(this, seed_ * 0x9E3779B97F4A7C15ull + count_++, lo_, hi_, yaw_w_, &draws_);
  }
  //! Uniform samples drawn so far by every sampler of this space.
  std::uint64_t draws() const { return draws_; }

 private:
  Vec3 lo_, hi_;
  double yaw_w_;
  std::uint64_t seed_;
  mutable std::uint64_t count_ = 0;
  mutable std::uint64_t draws_ = 0;
};

Pose to_pose(const ob::State* s) {
  const auto* cs = s->as<ob::CompoundState>();
  const double* r = cs->as<ob::RealVectorStateSpace::StateType>(0)->values;
  return {Vec3(r[0], r[1], r[2]), yaw_quat(cs->as<ob::SO2StateSpace::StateType>(1)->value)};
}

void set_state(ob::State* s, const Pose& T) {
  auto* cs = s->as<ob::CompoundState>();
  double* r = cs->as<ob::RealVectorStateSpace::StateType>(0)->values;
  for (int i = 0; i < 3; ++i) r[i] = T.p_W[i];
  cs->as<ob::SO2StateSpace::StateType>(1)->value = yaw_of(T.q_W_B);
}

class Validity final : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, const PoseValidity& v) : ob::StateValidityChecker(si), v_(v) {}
  bool isValid(const ob::State* s) const override { return si_->satisfiesBounds(s) && v_.valid(to_pose(s)); }

 private:
  const PoseValidity& v_;
};

// Straight motions (the space's interpolation: position linear, yaw the short way) checked at
// n = ceil(max sphere displacement / res) poses, the end included.
class Motion final : public ob::MotionValidator {
 public:
  Motion(const ob::SpaceInformationPtr& si, const PoseValidity& v, double res) : ob::MotionValidator(si), v_(v), res_(res) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    std::pair<ob::State*, double> unused{nullptr, 0.0};
    return check(a, b, unused);
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last) const override {
    return check(a, b, last);
  }

 private:
  bool check(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last) const {
    const int n = std::max(1, static_cast<int>(std::ceil(v_.max_sphere_displacement_m(to_pose(a), to_pose(b)) / res_ - 1e-12)));
    ob::State* t = si_->allocState();
    bool ok = true;
    int i = 1;
    for (; i <= n; ++i) {
      si_->getStateSpace()->interpolate(a, b, static_cast<double>(i) / n, t);
      if (!si_->isValid(t)) {
        ok = false;
        break;
      }
    }
    if (!ok && last.first) {
      si_->getStateSpace()->interpolate(a, b, static_cast<double>(i - 1) / n, last.first);
      last.second = static_cast<double>(i - 1) / n;
    }
    si_->freeState(t);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  const PoseValidity& v_;
  double res_;
};

// Path length with informed sampling by rejection from the (seeded) default sampler: the direct
// informed sampler's generator cannot be seeded.
class PathLength final : public ob::PathLengthOptimizationObjective {
 public:
  using ob::PathLengthOptimizationObjective::PathLengthOptimizationObjective;
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pd, unsigned int max_calls) const override {
    return std::make_shared<ob::RejectionInfSampler>(pd, max_calls);
  }
};

template <class Base>
class Seeded final : public Base {
 public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint32_t seed) : Base(si) { this->rng_.setLocalSeed(seed); }
};

double length_of(const std::vector<Pose>& p) {
  double l = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) l += (p[i].p_W - p[i - 1].p_W).norm();
  return l;
}

// Greedy shortcut: from each kept pose, the farthest later pose reachable by a valid motion.
std::vector<Pose> shortcut(const std::vector<Pose>& p, const PoseValidity& v, double res) {
  std::vector<Pose> out{p.front()};
  std::size_t i = 0;
  while (i + 1 < p.size()) {
    std::size_t j = p.size() - 1;
    while (j > i + 1 && !v.motion_valid(p[i], p[j], res)) --j;
    out.push_back(p[j]);
    i = j;
  }
  return out;
}

// Yaw along the horizontal tangent, blended from the first waypoint's orientation over the
// first blend_m and into the last one's over the last blend_m.
std::vector<Waypoint> with_tangent_yaw(const std::vector<Waypoint>& w, double blend_m) {
  std::vector<Waypoint> out = w;
  const std::size_t n = w.size();
  if (n < 2) return out;
  std::vector<double> arc(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) arc[i] = arc[i - 1] + (w[i].p_W - w[i - 1].p_W).norm();
  double yaw = yaw_of(w.front().q_W_B);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = i + 1 < n ? i + 1 : i;
    const std::size_t k = i + 1 < n ? i : i - 1;
    const Vec3 d = w[j].p_W - w[k].p_W;
    if (std::hypot(d.x(), d.y()) > 1e-6) yaw = std::atan2(d.y(), d.x());
    Quat q = yaw_quat(yaw);
    if (blend_m > 0 && arc[i] < blend_m) q = w.front().q_W_B.slerp(arc[i] / blend_m, q);
    const double rem = arc.back() - arc[i];
    if (blend_m > 0 && rem < blend_m) q = w.back().q_W_B.slerp(rem / blend_m, q);
    out[i].q_W_B = q.normalized();
  }
  out.front().q_W_B = w.front().q_W_B;
  out.back().q_W_B = w.back().q_W_B;
  return out;
}

// The start's orientation blended into the goal's over the first blend_m, then the goal's.
std::vector<Waypoint> with_goal_yaw(const std::vector<Waypoint>& w, double blend_m) {
  std::vector<Waypoint> out = w;
  double arc = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (i > 0) arc += (w[i].p_W - w[i - 1].p_W).norm();
    const double f = blend_m > 0 ? std::min(1.0, arc / blend_m) : 1.0;
    out[i].q_W_B = w.front().q_W_B.slerp(f, w.back().q_W_B).normalized();
  }
  out.front().q_W_B = w.front().q_W_B;
  out.back().q_W_B = w.back().q_W_B;
  return out;
}

}  // namespace

const char* to_string(PlannerKind k) {
  switch (k) {
    case PlannerKind::RrtStar: return "rrtstar";
    case PlannerKind::InformedRrtStar: return "informed_rrtstar";
    case PlannerKind::BitStar: return "bitstar";
    case PlannerKind::RrtConnect: return "rrtconnect";
  }
  return "?";
}

bool parse_planner_kind(std::string_view name, PlannerKind* kind) {
  for (PlannerKind k : {PlannerKind::RrtStar, PlannerKind::InformedRrtStar, PlannerKind::BitStar, PlannerKind::RrtConnect})
    if (name == to_string(k)) {
      *kind = k;
      return true;
    }
  return false;
}

const char* to_string(PlanPathStatus s) {
  switch (s) {
    case PlanPathStatus::Ok: return "ok";
    case PlanPathStatus::StartInCollision: return "start_in_collision";
    case PlanPathStatus::GoalInCollision: return "goal_in_collision";
    case PlanPathStatus::OutOfBounds: return "out_of_bounds";
    case PlanPathStatus::NoPath: return "no_path";
    case PlanPathStatus::InvalidInput: return "invalid_input";
  }
  return "?";
}

std::vector<std::string> GlobalPlannerParams::validate(const std::string& prefix) const {
  std::vector<std::string> p;
  auto bad = [&](const char* f, const std::string& what) { p.push_back(prefix + f + " " + what); };
  if (!(std::isfinite(time_s) && time_s > 0)) bad("time_s", "must be > 0, got " + format_number(time_s));
  if (iterations < 1) bad("iterations", "must be >= 1, got " + std::to_string(iterations));
  if (!(std::isfinite(spacing_m) && spacing_m > 0)) bad("spacing_m", "must be > 0, got " + format_number(spacing_m));
  if (!(std::isfinite(motion_resolution_m) && motion_resolution_m >= 0))
    bad("motion_resolution_m", "must be >= 0, got " + format_number(motion_resolution_m));
  if (!(std::isfinite(yaw_weight_m_per_rad) && yaw_weight_m_per_rad > 0))
    bad("yaw_weight_m_per_rad", "must be > 0, got " + format_number(yaw_weight_m_per_rad));
  if (!(std::isfinite(range_m) && range_m >= 0)) bad("range_m", "must be >= 0, got " + format_number(range_m));
  if (!(std::isfinite(unknown_margin_m) && unknown_margin_m >= 0))
    bad("unknown_margin_m", "must be >= 0, got " + format_number(unknown_margin_m));
  if (!(std::isfinite(unknown_margin_ramp_per_m) && unknown_margin_ramp_per_m > 0))
    bad("unknown_margin_ramp_per_m", "must be > 0, got " + format_number(unknown_margin_ramp_per_m));
  if (!(std::isfinite(margin_hold_m) && margin_hold_m >= 0)) bad("margin_hold_m", "must be >= 0, got " + format_number(margin_hold_m));
  if (!(std::isfinite(blend_m) && blend_m >= 0)) bad("blend_m", "must be >= 0, got " + format_number(blend_m));
  if (has_ramp_origin && (!all_finite(ramp_origin_W.p_W) || !ramp_origin_W.q_W_B.coeffs().allFinite()))
    bad("ramp_origin_W", "must be finite");
  if (!all_finite(bounds_lo_W) || !all_finite(bounds_hi_W) || !(bounds_lo_W.array() < bounds_hi_W.array()).all())
    bad("bounds", "must be finite with lo < hi on every axis, got " + vec_text(bounds_lo_W) + " .. " + vec_text(bounds_hi_W));
  return p;
}

Pose level_pose(const Pose& T) { return {T.p_W, yaw_quat(yaw_of(T.q_W_B))}; }

PathPlanResult plan_path(const VehicleModel& vehicle, const DistanceQuery& static_map, const DistanceQuery* unknown,
                         const Pose& start_W, const Pose& goal_W, const GlobalPlannerParams& params) {
  PathPlanResult res;
  std::vector<std::string> problems = params.validate();
  for (auto& e : vehicle.validate()) problems.push_back(std::move(e));
  if (!all_finite(start_W.p_W) || !start_W.q_W_B.coeffs().allFinite()) problems.push_back("start pose is not finite");
  if (!all_finite(goal_W.p_W) || !goal_W.q_W_B.coeffs().allFinite()) problems.push_back("goal pose is not finite");
  if (!problems.empty()) {
    res.status = PlanPathStatus::InvalidInput;
    res.message = problems.front();
    for (std::size_t i = 1; i < problems.size(); ++i) res.message += "; " + problems[i];
    return res;
  }
  PoseValidity validity(vehicle, &static_map, unknown, params.unknown_margin_m);
  const double res_m = params.motion_resolution_m > 0 ? params.motion_resolution_m : vehicle.inflation_m;
  const Pose start = level_pose(start_W), goal = level_pose(goal_W);
  validity.ramp_margin_from(params.has_ramp_origin ? params.ramp_origin_W : start, params.unknown_margin_ramp_per_m,
                           params.admit_start_in_inflation, params.margin_hold_m);
  auto inside = [&](const Vec3& p) { return (p.array() >= params.bounds_lo_W.array()).all() && (p.array() <= params.bounds_hi_W.array()).all(); };
  for (const auto& [T, what] : {std::pair{start, "start"}, std::pair{goal, "goal"}}) {
    if (!inside(T.p_W)) {
      res.status = PlanPathStatus::OutOfBounds;
      res.message = std::string(what) + " " + vec_text(T.p_W) + " is outside the search box " + vec_text(params.bounds_lo_W) +
                    " .. " + vec_text(params.bounds_hi_W);
      return res;
    }
    if (auto c = validity.first_contact(T)) {
      res.status = std::string(what) == "start" ? PlanPathStatus::StartInCollision : PlanPathStatus::GoalInCollision;
      char yaw[32];
      std::snprintf(yaw, sizeof yaw, "%.1f", yaw_of(T.q_W_B) * 180.0 / kPi);
      res.message = std::string(what) + " " + vec_text(T.p_W) + " (yaw " + yaw + " deg, level) is in collision: " + c->text();
      return res;
    }
  }

  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto space = std::make_shared<PoseYawSpace>(params.bounds_lo_W, params.bounds_hi_W, params.yaw_weight_m_per_rad, params.seed);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<Validity>(si, validity));
  si->setMotionValidator(std::make_shared<Motion>(si, validity, res_m));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  {
    ob::ScopedState<> s(space), g(space);
    set_state(s.get(), start);
    set_state(g.get(), goal);
    pdef->setStartAndGoalStates(s, g, 1e-9);
  }
  pdef->setOptimizationObjective(std::make_shared<PathLength>(si));
  const auto rng_seed = static_cast<std::uint32_t>((params.seed * 0x2545F4914F6CDD1Dull) >> 32) | 1u;
  ob::PlannerPtr planner;
  std::function<unsigned()> iterations;
  if (params.planner == PlannerKind::BitStar) {
    auto p = std::make_shared<og::BITstar>(si);
    iterations = [p] { return p->numIterations(); };
    planner = p;
  } else if (params.planner == PlannerKind::RrtConnect) {
    auto p = std::make_shared<Seeded<og::RRTConnect>>(si, rng_seed);
    if (params.range_m > 0) p->setRange(params.range_m);
    const PoseYawSpace* sp = space.get();
    iterations = [sp] { return static_cast<unsigned>(std::min<std::uint64_t>(sp->draws(), ~0u)); };
    planner = p;
  } else {
    std::shared_ptr<og::RRTstar> p;
    if (params.planner == PlannerKind::InformedRrtStar) p = std::make_shared<Seeded<og::InformedRRTstar>>(si, rng_seed);
    else p = std::make_shared<Seeded<og::RRTstar>>(si, rng_seed);
    if (params.range_m > 0) p->setRange(params.range_m);
    iterations = [p] { return p->numIterations(); };
    planner = p;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  const auto t0 = std::chrono::steady_clock::now();
  const auto cap = static_cast<unsigned>(params.iterations);
  bool hit = false;
  ob::PlannerTerminationCondition ptc([&] {
    if (iterations() >= cap) return true;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= params.time_s) hit = true;
    return hit;
  });
  planner->solve(ptc);
  res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.iterations = static_cast<int>(iterations());
  res.budget_hit = hit;
  if (!pdef->hasExactSolution()) {
    res.status = PlanPathStatus::NoPath;
    char buf[160];
    std::snprintf(buf, sizeof buf, "no path found by %s within %d iterations / %.2f s (%s)", to_string(params.planner),
                  res.iterations, res.time_s, hit ? "the time budget ran out" : "iteration limit");
    res.message = buf;
    return res;
  }
  auto* sol = pdef->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Pose> raw;
  for (std::size_t i = 0; i < sol->getStateCount(); ++i) raw.push_back(to_pose(sol->getState(i)));
  raw.front() = start;
  raw.back() = goal;
  res.raw_length_m = length_of(raw);

  std::vector<Pose> best = raw;
  if (params.smooth) {
    std::vector<Pose> cut = shortcut(raw, validity, res_m);
    og::PathGeometric path(si);
    for (const Pose& T : cut) {
      ob::State* s = si->allocState();
      set_state(s, T);
      path.append(s);
      si->freeState(s);
    }
    og::PathSimplifier(si).smoothBSpline(path, 3);  // keeps only changes whose motions are valid
    std::vector<Pose> smooth;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) smooth.push_back(to_pose(path.getState(i)));
    smooth.front() = start;
    smooth.back() = goal;
    std::vector<Waypoint> dense = densify(smooth, params.spacing_m);
    if (dense_path_valid(dense, validity, res_m)) {
      res.waypoints = std::move(dense);
      res.smoothed = true;
    }
  }
  if (res.waypoints.empty()) {
    std::vector<Waypoint> dense = densify(best, params.spacing_m);
    if (!dense_path_valid(dense, validity, res_m)) {
      res.status = PlanPathStatus::NoPath;
      res.message = "the planner's path fails the final dense check (a motion below the check resolution)";
      return res;
    }
    res.waypoints = std::move(dense);
  }
  // Orientation: the goal's yaw (goal_yaw), else the tangent's (tangent_yaw, or goal_yaw's
  // fallback), else the planned yaw; each kept only if the dense path still passes the check.
  bool reyawed = false;
  if (params.goal_yaw) {
    std::vector<Waypoint> t = with_goal_yaw(res.waypoints, params.blend_m);
    if (dense_path_valid(t, validity, res_m)) res.waypoints = std::move(t), reyawed = true;
  }
  if (!reyawed && (params.tangent_yaw || params.goal_yaw)) {
    std::vector<Waypoint> t = with_tangent_yaw(res.waypoints, params.blend_m);
    if (dense_path_valid(t, validity, res_m)) res.waypoints = std::move(t), reyawed = true;
  }
  res.tangent_yaw = reyawed;
  std::vector<Pose> out;
  for (const auto& w : res.waypoints) out.push_back({w.p_W, w.q_W_B});
  res.length_m = length_of(out);
  res.status = PlanPathStatus::Ok;
  res.message = std::string(to_string(params.planner)) + ": " + std::to_string(res.waypoints.size()) + " waypoints";
  return res;
}

}  // namespace omnidwa::global
