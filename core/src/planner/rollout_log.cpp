#include <algorithm>

#include "cycle_context.hpp"
#include "omnidwa/rollout_log.hpp"

namespace omnidwa {

const char* to_string(RolloutRejection r) {
  switch (r) {
    case RolloutRejection::None: return "none";
    case RolloutRejection::StaticMap: return "static";
    case RolloutRejection::Unknown: return "unknown";
    case RolloutRejection::Tilt: return "tilt";
    case RolloutRejection::Unobserved: return "unobserved";
  }
  return "?";
}

const char* to_string(LoggedRolloutKind k) {
  switch (k) {
    case LoggedRolloutKind::Chosen: return "chosen";
    case LoggedRolloutKind::Best: return "best";
    case LoggedRolloutKind::Rejected: return "rejected";
  }
  return "?";
}

namespace planner_detail {

namespace {

// The reason of sample i, in the order check_validity tests them.
RolloutRejection rejection_of(const SampleBuffers& s, std::uint32_t i) {
  if (s.constraint[i] == kTiltEnvelope) return RolloutRejection::Tilt;
  if (s.hit_static[i] >= 0) return RolloutRejection::StaticMap;
  if (s.hit_unknown[i] >= 0) return RolloutRejection::Unknown;
  if (s.constraint[i] == kBrakingRule) return RolloutRejection::Unobserved;
  return RolloutRejection::None;
}

}  // namespace

void select_logged_rollouts(const SampleBuffers& s, const LogSelectionInput& in, std::size_t k, RolloutLog& out) {
  out.clear();
  out.poses_per_rollout = in.poses;
  out.horizon_s = in.horizon_s;
  const std::size_t n = in.n;
  out.rollouts.reserve(1 + 2 * k);  // the most there can be: no growth after the first call
  out.poses.reserve((1 + 2 * k) * in.poses);
  auto for_each = [&](auto&& f) {
    if (in.all_samples)
      for (std::uint32_t i = 0; i < n; ++i) f(i);
    else
      for (const std::uint32_t i : in.evaluated) f(i);
  };
  auto add = [&](std::uint32_t i, LoggedRolloutKind kind) {
    LoggedRollout& r = out.rollouts.emplace_back();
    r.kind = kind;
    r.sample = i;
  };
  if (in.best < n) add(static_cast<std::uint32_t>(in.best), LoggedRolloutKind::Chosen);

  // The k best others: an insertion-sorted window of out.rollouts by (J, sample).
  const std::size_t first_best = out.rollouts.size();
  auto before = [&](std::uint32_t a, std::uint32_t b) {
    return s.total[a] < s.total[b] || (s.total[a] == s.total[b] && a < b);
  };
  if (k > 0)
    for_each([&](std::uint32_t i) {
      if (i == in.best || !(s.total[i] < CycleContext::kInf)) return;  // not scored in full, or invalid
      const std::size_t m = out.rollouts.size() - first_best;
      if (m == k && !before(i, out.rollouts.back().sample)) return;
      if (m < k) add(i, LoggedRolloutKind::Best);
      std::size_t j = out.rollouts.size() - 1;
      for (; j > first_best && before(i, out.rollouts[j - 1].sample); --j) out.rollouts[j].sample = out.rollouts[j - 1].sample;
      out.rollouts[j].sample = i;
    });

  // Up to k rejected ones, evenly spread over the rejected in evaluation order: ranks
  // floor(j R / k) of the R rejected, j = 0 .. min(k, R) - 1.
  std::size_t R = 0;
  for_each([&](std::uint32_t i) { R += rejection_of(s, i) != RolloutRejection::None; });
  const std::size_t take = std::min(k, R);
  std::size_t j = 0, rank = 0;
  if (take > 0)
    for_each([&](std::uint32_t i) {
      if (j >= take || rejection_of(s, i) == RolloutRejection::None) return;
      if (rank == j * R / take) add(i, LoggedRolloutKind::Rejected), ++j;
      ++rank;
    });

  // Their details and poses.
  constexpr double kNaN = CycleContext::kNaN;
  for (LoggedRollout& r : out.rollouts) {
    const std::uint32_t i = r.sample;
    r.stage = s.stages[i];
    r.twist_B = s.twists.get(i);
    r.rejection = rejection_of(s, i);
    r.first_collision_pose = r.rejection == RolloutRejection::StaticMap ? s.hit_static[i]
                             : r.rejection == RolloutRejection::Unknown ? s.hit_unknown[i]
                                                                        : -1;
    if (r.kind == LoggedRolloutKind::Rejected) {
      r.total = kNaN;
      r.costs.fill(kNaN);
      r.weighted.fill(kNaN);
    } else {
      r.total = s.total[i];
      for (int t = 0; t < kCostTermCount; ++t) {
        // The chosen one's weight-0 terms are scored for it alone (write_result); another's only
        // when every term is scored (record_all_rollouts).
        const bool scored = in.w[t] != 0.0 || in.all_terms_scored || r.kind == LoggedRolloutKind::Chosen;
        r.costs[t] = scored ? s.costs[t][i] : kNaN;
        r.weighted[t] = scored ? in.w[t] * s.costs[t][i] : 0.0;
      }
    }
    for (std::size_t p = 0; p < in.poses; ++p) out.poses.push_back(s.rollouts.pose(i, p));
  }
}

}  // namespace planner_detail
}  // namespace omnidwa
