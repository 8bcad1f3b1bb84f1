#pragma once
// The weight grid of a sweep (paper section III-C): which weights are swept over which
// values, the configurations in their fixed enumeration order, and shards of them.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "omnidwa/cost_weights.hpp"
#include "omnidwa/planner_config.hpp"

namespace omnidwa::experiments {

//! The weight a grid key names: a term (kCostTerms) of the Standard set (eq. 2) or the Agile
//! set (eq. 9).
struct WeightKey {
  bool agile = false;
  CostTermId term = CostTermId::Goal;
  //! Canonical position: Standard terms 0 .. kCostTermCount - 1, then the Agile ones.
  int rank() const { return (agile ? kCostTermCount : 0) + static_cast<int>(term); }
  //! Canonical key: kCostTerms[term].name, prefixed "agile." for the Agile set.
  std::string text() const;
  //! The weight this key names in the pair of sets (Standard, Agile).
  double& in(CostWeights& standard_set, CostWeights& agile_set) const {
    return (agile ? agile_set : standard_set)[term];
  }
};

//! "NAME", "standard.NAME" or "agile.NAME" with NAME a kCostTerms name; nullopt otherwise.
std::optional<WeightKey> parse_weight_key(std::string_view key);

//! One swept weight: key "NAME" (a kCostTerms name: the Standard weights, eq. 2), or the same
//! prefixed "agile." (the Agile weights, eq. 9).
struct WeightAxis {
  std::string key;
  std::vector<double> values;
};

//! Axes in CANONICAL order (the Standard terms in kCostTerms order, then agile.* in the same
//! order), whatever order the text gave them in.
struct WeightGrid {
  std::vector<WeightAxis> axes;
  //! Canonical text ("goal=10:50:10,head=0:40:10"), the same for equivalent inputs.
  std::string text;
  //! Product of the axis sizes (before all-zero configurations are dropped).
  std::size_t product_size() const;
};

//! Parses `KEY=SPEC[,KEY=SPEC...]`, SPEC = `start:stop:step` (values start, start + step,
//! ... while <= stop + 1e-9 step, i.e. stop inclusive when it lies on the grid; each value
//! computed as start + i step and rounded to 1e-9) or one value `v`. Whitespace around
//! tokens is ignored. Throws std::invalid_argument naming the bad token for: a token without
//! '=', an unknown key, a key given twice, a value that is not a finite number, a negative
//! value, step <= 0, stop < start, more than 10000 values on an axis or 10^6 configurations.
WeightGrid parse_weight_grid(std::string_view text);

struct SweepConfig {
  int index = 0;                  //!< 0-based, in enumeration order
  std::vector<double> values;     //!< one per axis, in axis order
  CostWeights standard;           //!< the full weight sets this configuration flies with
  CostWeights agile;
};

//! The Cartesian product in a fixed order: row-major over the canonical axes (the first axis
//! varies slowest, the last fastest); weights not on an axis keep `base`'s values.
//! Configurations whose Standard weights are all zero are dropped (J would be constant) and
//! the rest numbered 0, 1, 2, ... contiguously.
std::vector<SweepConfig> enumerate_grid(const WeightGrid& grid, const PlannerConfig& base);

//! Shard K of M (1 <= K <= M): configuration i belongs to it iff i % M == K - 1, so shards
//! interleave and each gets a similar mix of cheap and expensive configurations.
struct Shard {
  int index = 1;
  int count = 1;
  bool contains(int config_index) const { return config_index % count == index - 1; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};
//! "K/M"; std::invalid_argument naming the text otherwise.
Shard parse_shard(std::string_view text);

}  // namespace omnidwa::experiments
