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

void assign_stages(const SamplerConfig& c, std::vector<SampleStage>& stages) {
  const std::size_t n = static_cast<std::size_t>(c.samples) + 2;
  stages.resize(n);
  stages[0] = SampleStage::Current;
  stages[1] = SampleStage::PreviousBest;
  const StageCounts counts = stage_counts(c);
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
  }
}

namespace {

// The caller's sequential generator through the standard distributions (the original stream).
struct SequentialDraws {
  Rng& rng;
  std::uniform_real_distribution<double> unit{0.0, 1.0};
  std::normal_distribution<double> gauss{0.0, 1.0};
  std::uniform_int_distribution<int> mask_dist{1, 63};
  double uniform() { return unit(rng); }
  double normal() { return gauss(rng); }
  int mask() { return mask_dist(rng); }
};

// A counter-based stream per sample (SplitMix64 on seed and index): every sample's values
// depend only on (seed, index), so chunks can be drawn in any order and on any thread. The
// Gaussian is Marsaglia's polar method, written out here so that the stream is the same with
// every standard library.
struct StreamDraws {
  std::uint64_t state;
  double spare = 0.0;
  bool has_spare = false;
  StreamDraws(std::uint64_t seed, std::uint64_t index) : state(seed ^ (index * 0xD1B54A32D192ED03ull)) {}
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {
    if (has_spare) {
      has_spare = false;
      return spare;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare = v * m;
    has_spare = true;
    return u * m;
  }
  int mask() { return 1 + static_cast<int>(((next() >> 32) * 63u) >> 32); }  // 1..63
};

template <class Draws>
void draw_sample(Draws& g, SampleStage stage, const DynamicWindow& w, const std::array<double, 6>& best,
                 double sigma, double a[6]) {
  switch (stage) {
    case SampleStage::Exploration:
    case SampleStage::Uniform:
      for (int d = 0; d < 6; ++d) a[d] = std::min(w.hi[d], w.lo[d] + g.uniform() * (w.hi[d] - w.lo[d]));
      break;
    case SampleStage::Focused:
      for (int d = 0; d < 6; ++d)
        a[d] = std::clamp(best[d] + g.normal() * sigma * (w.hi[d] - w.lo[d]), w.lo[d], w.hi[d]);
      break;
    case SampleStage::Boundary: {
      // A uniform point with a random non-empty subset of axes pinned to min or max.
      const int mask = g.mask();
      for (int d = 0; d < 6; ++d) {
        const double r = g.uniform();
        if (mask & (1 << d)) a[d] = (r < 0.5) ? w.lo[d] : w.hi[d];
        else a[d] = std::min(w.hi[d], w.lo[d] + r * (w.hi[d] - w.lo[d]));
      }
      break;
    }
    default: break;
  }
}

}  // namespace

void sample_twists(const SamplerConfig& c, const DynamicWindow& w, const Twist& current,
                   const Twist& previous_best, Rng& rng, TwistBatch& twists,
                   std::vector<SampleStage>& stages) {
  const std::size_t n = static_cast<std::size_t>(c.samples) + 2;
  twists.resize(n);
  assign_stages(c, stages);
  twists.set(0, w.clip(current));
  twists.set(1, w.clip(previous_best));
  const auto best = w.clip(previous_best).to_array();
  SequentialDraws g{rng};
  for (std::size_t i = 2; i < n; ++i) {
    double a[6] = {0, 0, 0, 0, 0, 0};
    draw_sample(g, stages[i], w, best, c.focused_sigma, a);
    for (int d = 0; d < 6; ++d) twists.v[d][i] = a[d];
  }
}

void sample_twists_streams(const SamplerConfig& c, const DynamicWindow& w, const Twist& current,
                           const Twist& previous_best, std::uint64_t seed, std::span<const SampleStage> stages,
                           TwistBatch& twists, std::size_t first, std::size_t last) {
  const auto best = w.clip(previous_best).to_array();
  for (std::size_t i = first; i < last; ++i) {
    if (i == 0) {
      twists.set(0, w.clip(current));
      continue;
    }
    if (i == 1) {
      twists.set(1, w.clip(previous_best));
      continue;
    }
    StreamDraws g(seed, i);
    double a[6] = {0, 0, 0, 0, 0, 0};
    draw_sample(g, stages[i], w, best, c.focused_sigma, a);
    for (int d = 0; d < 6; ++d) twists.v[d][i] = a[d];
  }
}

}  // namespace omnidwa
