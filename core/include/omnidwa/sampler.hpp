#pragma once
// Velocity samplers (paper section II-A). Uniform: the paper's "random" baseline.
// Adaptive: three stages, Exploration (e_r, uniform over the window), Focused-Search
// (f_r, Gaussian around the previous best command, std dev sigma) and Boundary-Search
// (b_r, on the window's limits), with e_r + f_r + b_r = 1.
#include <cstdint>
#include <random>
#include <span>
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
  //! true (default): every sample draws from its own counter-based stream seeded by one draw
  //! of the caller's generator per cycle (sample_twists_streams), so sampling runs inside the
  //! parallel evaluation and is identical for any thread count. false: the original sequential
  //! std::mt19937_64 stream through the standard distributions (sample_twists), as in the
  //! first releases. Both draw from the same distributions; only the random numbers differ.
  bool parallel_streams = true;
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

//! The stage of every slot [0, N + 2): Current, PreviousBest, then the interleaved stages
//! (largest-deficit order). Depends on the configuration alone.
void assign_stages(const SamplerConfig& c, std::vector<SampleStage>& stages);

//! Fills twists[first, last) (twists already sized N + 2, stages from assign_stages) with the
//! same slots and distributions as sample_twists, each sample from its own counter-based
//! stream of (seed, index). Thread-safe for disjoint ranges; no allocation.
void sample_twists_streams(const SamplerConfig& c, const DynamicWindow& w, const Twist& current,
                           const Twist& previous_best, std::uint64_t seed, std::span<const SampleStage> stages,
                           TwistBatch& twists, std::size_t first, std::size_t last);

}  // namespace omnidwa
