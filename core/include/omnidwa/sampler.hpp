#pragma once
// Velocity samplers (paper section II-A). Uniform: the paper's "random" baseline.
// Adaptive: three stages, Exploration (e_r, uniform over the window), Focused-Search
// (f_r, Gaussian around the previous best command, std dev sigma) and Boundary-Search
// (b_r, on the window's limits), with e_r + f_r + b_r = 1.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "omnidwa/dynamic_window.hpp"
#include "omnidwa/rollout.hpp"

namespace omnidwa {

using Rng = std::mt19937_64;

enum class SamplerKind { Uniform, Adaptive };
enum class SampleStage : std::uint8_t { Current, PreviousBest, Exploration, Focused, Boundary, Uniform };
const char* to_string(SampleStage s);

struct SamplerConfig {
  SamplerKind kind = SamplerKind::Adaptive;
  int samples = 5000;              //!< N, the sampled commands (2 fixed ones come on top)
  double exploration_ratio = 0.5;  //!< e_r
  double focused_ratio = 0.25;     //!< f_r
  double boundary_ratio = 0.25;    //!< b_r
  //! sigma of Focused-Search, as a FRACTION OF EACH AXIS'S WINDOW WIDTH (dimensionless):
  //! the std dev on axis a is sigma * (hi_a - lo_a).
  double focused_sigma = 0.1;
  std::vector<std::string> validate() const;
};

//! Stage counts. Rounding: n_f = round(N f_r), n_b = round(N b_r) (half away from zero),
//! and exploration takes the rest, n_e = N - n_f - n_b, so the counts always sum to N and
//! each is within 1 of N times its ratio. Uniform: all N are Uniform.
struct StageCounts {
  int exploration = 0, focused = 0, boundary = 0, uniform = 0;
};
StageCounts stage_counts(const SamplerConfig& c);

//! Fills twists[0, N + 2) and stages[0, N + 2): slot 0 is the current twist (zero
//! acceleration), slot 1 the previous best command, both clipped into the window; then
//! the N samples with the stages INTERLEAVED in proportion (largest-deficit order), so
//! that any prefix holds every stage in its share (fair for an anytime cut-off).
//! Deterministic for a given rng state; allocates only when N grows.
void sample_twists(const SamplerConfig& c, const DynamicWindow& w, const Twist& current,
                   const Twist& previous_best, Rng& rng, TwistBatch& twists,
                   std::vector<SampleStage>& stages);

}  // namespace omnidwa
