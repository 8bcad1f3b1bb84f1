#include "omnidwa/sampler.hpp"

#include <algorithm>
#include <cmath>

namespace omnidwa {

const char* to_string(SampleStage s) {
  switch (s) {
    case SampleStage::Current: return "current";
    case SampleStage::PreviousBest: return "previous_best";
    case SampleStage::Exploration: return "exploration";
    case SampleStage::Focused: return "focused";
    case SampleStage::Boundary: return "boundary";
    case SampleStage::Uniform: return "uniform";
  }
  return "?";
}

std::vector<std::string> SamplerConfig::validate() const {
  std::vector<std::string> p;
  auto ratio = [&](const char* name, double v) {
    if (!std::isfinite(v) || v < 0.0 || v > 1.0)
      p.push_back(std::string("sampler.") + name + " must be in [0, 1], got " + std::to_string(v));
  };
  if (samples < 1) p.push_back("sampler.samples must be >= 1, got " + std::to_string(samples));
  if (kind == SamplerKind::Adaptive) {
    ratio("exploration_ratio", exploration_ratio);
    ratio("focused_ratio", focused_ratio);
    ratio("boundary_ratio", boundary_ratio);
    const double sum = exploration_ratio + focused_ratio + boundary_ratio;
    if (!(std::abs(sum - 1.0) <= 1e-9))
      p.push_back("sampler: exploration_ratio + focused_ratio + boundary_ratio must be 1, got " +
                  std::to_string(sum));
    if (!std::isfinite(focused_sigma) || focused_sigma <= 0.0)
      p.push_back("sampler.focused_sigma must be finite and > 0, got " + std::to_string(focused_sigma));
  }
  return p;
}

StageCounts stage_counts(const SamplerConfig& c) {
  StageCounts s;
  if (c.kind == SamplerKind::Uniform) {
    s.uniform = c.samples;
    return s;
  }
  s.focused = static_cast<int>(std::lround(c.samples * c.focused_ratio));
  s.boundary = static_cast<int>(std::lround(c.samples * c.boundary_ratio));
  s.focused = std::min(s.focused, c.samples);
  s.boundary = std::min(s.boundary, c.samples - s.focused);
  s.exploration = c.samples - s.focused - s.boundary;
  return s;
}

void sample_twists(const SamplerConfig& c, const DynamicWindow& w, const Twist& current,
                   const Twist& previous_best, Rng& rng, TwistBatch& twists,
                   std::vector<SampleStage>& stages) {
  const std::size_t n = static_cast<std::size_t>(c.samples) + 2;
  twists.resize(n);
  stages.resize(n);
  twists.set(0, w.clip(current));
  stages[0] = SampleStage::Current;
  twists.set(1, w.clip(previous_best));
  stages[1] = SampleStage::PreviousBest;

  const StageCounts counts = stage_counts(c);
  const auto best = w.clip(previous_best).to_array();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_int_distribution<int> mask_dist(1, 63);

  const int total[4] = {counts.exploration, counts.focused, counts.boundary, counts.uniform};
  const SampleStage kind[4] = {SampleStage::Exploration, SampleStage::Focused, SampleStage::Boundary,
                               SampleStage::Uniform};
  int done[4] = {0, 0, 0, 0};
  for (std::size_t i = 2; i < n; ++i) {
    // Largest deficit first: stage s is due (i-1) * total_s / N - done_s samples.
    const double frac = static_cast<double>(i - 1) / static_cast<double>(c.samples);
    int s_pick = -1;
    double best_deficit = -1e300;
    for (int s = 0; s < 4; ++s) {
      if (done[s] >= total[s]) continue;
      const double deficit = frac * total[s] - done[s];
      if (deficit > best_deficit) best_deficit = deficit, s_pick = s;
    }
    ++done[s_pick];
    stages[i] = kind[s_pick];
    double a[6];
    switch (kind[s_pick]) {
      case SampleStage::Exploration:
      case SampleStage::Uniform:
        for (int d = 0; d < 6; ++d) a[d] = std::min(w.hi[d], w.lo[d] + unit(rng) * (w.hi[d] - w.lo[d]));
        break;
      case SampleStage::Focused:
        for (int d = 0; d < 6; ++d)
          a[d] = std::clamp(best[d] + gauss(rng) * c.focused_sigma * (w.hi[d] - w.lo[d]), w.lo[d], w.hi[d]);
        break;
      case SampleStage::Boundary: {
        // A uniform point with a random non-empty subset of axes pinned to min or max.
        const int mask = mask_dist(rng);
        for (int d = 0; d < 6; ++d) {
          const double r = unit(rng);
          if (mask & (1 << d)) a[d] = (r < 0.5) ? w.lo[d] : w.hi[d];
          else a[d] = std::min(w.hi[d], w.lo[d] + r * (w.hi[d] - w.lo[d]));
        }
        break;
      }
      default: break;
    }
    for (int d = 0; d < 6; ++d) twists.v[d][i] = a[d];
  }
}

}  // namespace omnidwa
