#include "omnidwa/sampler.hpp"
#include "omnidwa/config/planner_settings.hpp"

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
  std::vector<std::string> p = config::range_problems(*this, "sampler");
  if (kind == SamplerKind::Adaptive) {
    const double sum = exploration_ratio + focused_ratio + boundary_ratio;
    if (!(std::abs(sum - 1.0) <= 1e-9))
      p.push_back("sampler: exploration_ratio + focused_ratio + boundary_ratio must be 1, got " + format_number(sum));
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

// The standard normal by the ziggurat method (Marsaglia & Tsang, "The Ziggurat Method for
// Generating Random Variables", J. Stat. Softw. 5(8), 2000) with kLayers = 256 layers of equal
// area v under f(x) = exp(-x^2 / 2), x >= 0 (n = kLayers):
//   x[1] = r, x[i + 1] = f^-1(f(x[i]) + v / x[i]) for i = 1 .. n - 2, x[n] = 0,
//   v = r f(r) + integral_r^inf f = r f(r) + sqrt(pi / 2) erfc(r / sqrt(2)),
//   x[0] = v / f(r).
// Layer 0 is the strip [0, r] x [0, f(r)] plus the tail beyond r (area v), drawn as the
// rectangle [0, x[0]] x [0, f(r)]; layer i >= 1 is the rectangle [0, x[i]] x [f(x[i]),
// f(x[i + 1])], of area x[i] (f(x[i + 1]) - f(x[i])) = v, whose core [0, x[i + 1]) lies entirely
// under f. r is the root, found by bisection, for which the top layer [0, x[n - 1]] x
// [f(x[n - 1]), 1] also has area v: r = 3.6541528853610088 and v = 0.0049286732339747 (the
// published constants; every layer's area is v to < 2e-13 relative). Built once at first use
// (function-local static: thread-safe initialisation) with std::exp, std::log and std::erfc.
struct Ziggurat {
  static constexpr int kLayers = 256;  // layer index: the low 8 bits of a draw
  // The fast path's data, one 16-byte entry per layer: x[i] * 2^-52 (maps a signed 53-bit
  // integer onto [-x[i], x[i]]) and x[i + 1] (the end of the layer's core).
  struct Layer {
    double scale, core;
  };
  Layer layer[kLayers];
  double x[kLayers + 1];  // x[0] = v / f(r), x[1] = r, ..., x[kLayers] = 0
  double f[kLayers + 1];  // f[i] = f(x[i]) (f[0] = 0: the base layer's floor)
  double r = 0.0;

  static const Ziggurat& get() {
    static const Ziggurat z;
    return z;
  }

 private:
  static double fx(double t) { return std::exp(-0.5 * t * t); }
  static double area(double r0) {  // v(r0)
    return r0 * fx(r0) + std::sqrt(kPi / 2.0) * std::erfc(r0 / std::sqrt(2.0));
  }
  // Builds x[1 .. kLayers - 1] for the base r0 and returns f(x[kLayers - 1]) + v / x[kLayers - 1] - 1,
  // the top layer's overshoot (decreasing in r0); +1 if the layers reach the top too early.
  double build(double r0) {
    const double v = area(r0);
    x[1] = r0;
    for (int i = 1; i < kLayers - 1; ++i) {
      const double y = fx(x[i]) + v / x[i];
      if (!(y < 1.0)) return 1.0;
      x[i + 1] = std::sqrt(-2.0 * std::log(y));
    }
    return fx(x[kLayers - 1]) + v / x[kLayers - 1] - 1.0;
  }

 public:
  Ziggurat() {
    // At r = 2 the layers reach the top too early (overshoot > 0), at r = 5 they fall short.
    double lo = 2.0, hi = 5.0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (!(mid > lo && mid < hi)) break;
      (build(mid) > 0.0 ? lo : hi) = mid;
    }
    r = std::abs(build(lo)) < std::abs(build(hi)) ? lo : hi;
    build(r);
    x[0] = area(r) / fx(r);
    x[kLayers] = 0.0;
    f[0] = 0.0;
    for (int i = 1; i < kLayers; ++i) f[i] = fx(x[i]);
    f[kLayers] = 1.0;
    for (int i = 0; i < kLayers; ++i) layer[i] = {x[i] * 0x1.0p-52, x[i + 1]};
  }
};

// A counter-based stream per sample (SplitMix64 on seed and index): every sample's values
// depend only on (seed, index), so chunks can be drawn in any order and on any thread. The
// Gaussian is the ziggurat above, written out here so that the stream is the same with every
// standard library (up to the last bits of std::exp / std::log in the tables and in the rare
// wedge and tail steps). One 64-bit draw gives the layer (bits 0-7) and a signed 53-bit uniform
// (bits 11-63, disjoint from the layer bits); it is returned as is in 98.5 % of the draws, the
// rest go through the wedge or tail test, both exact rejection steps (a rejected point starts
// again from a new draw), so the values are N(0, 1) distributed (test
// Sampler.StreamGaussianIsStandardNormal).
struct StreamDraws {
  std::uint64_t state;
  StreamDraws(std::uint64_t seed, std::uint64_t index) : state(seed ^ (index * 0xD1B54A32D192ED03ull)) {}
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform_open0() { return static_cast<double>((next() >> 11) + 1) * 0x1.0p-53; }  // (0, 1]
  double normal() {
    const Ziggurat& z = Ziggurat::get();
    for (;;) {
      const std::uint64_t u = next();
      const int i = static_cast<int>(u & (Ziggurat::kLayers - 1));
      // (u as signed) >> 11 is uniform on the integers [-2^52, 2^52); + 0.5 makes the grid
      // symmetric about 0 (exact in a double), so x is uniform on (-x[i], x[i]).
      const Ziggurat::Layer& l = z.layer[i];
      const double x = (static_cast<double>(static_cast<std::int64_t>(u) >> 11) + 0.5) * l.scale;
      if (std::abs(x) < l.core) [[likely]]
        return x;  // inside layer i's core [0, x[i + 1]), entirely under f
      if (i == 0) return tail(z.r, x < 0.0);
      // Wedge of layer i: x in [x[i + 1], x[i]); y uniform over the layer's height.
      if (z.f[i] + uniform() * (z.f[i + 1] - z.f[i]) < std::exp(-0.5 * x * x)) return x;
      // Rejected: start again from a new layer.
    }
  }
  // The tail |x| > r (Marsaglia 1964): r + E with E ~ Exp(r), accepted with probability
  // exp(-E^2 / 2), has density proportional to exp(-(r + E)^2 / 2).
  [[gnu::noinline]] double tail(double r, bool negative) {
    double e, y;
    do {
      e = -std::log(uniform_open0()) / r;
      y = -std::log(uniform_open0());
    } while (y + y < e * e);
    return negative ? -(r + e) : r + e;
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
        // The same values as `pinned ? (r < 0.5 ? lo : hi) : min(hi, lo + r (hi - lo))`, chosen
        // by table index instead of branches (the mask bits and r are random: branches on them
        // mispredict half the time).
        const double r = g.uniform();
        const double end[2] = {w.lo[d], w.hi[d]};
        const double pick[2] = {std::min(w.hi[d], w.lo[d] + r * (w.hi[d] - w.lo[d])), end[r >= 0.5]};
        a[d] = pick[(mask >> d) & 1];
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
