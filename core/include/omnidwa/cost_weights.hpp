#pragma once
// The table of the objective's terms (eq. 2) and their weights. Every place that needs a
// term's name, key or weight (planner, bounds, sweep grid, scenario reader, log, report)
// derives it from kCostTerms; a new term is one row here plus its maths in cost_terms.cpp.
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace omnidwa {

enum class CostTermId : int { Goal = 0, Path, Head, Look, Clear, Face };
inline constexpr int kCostTermCount = 6;

struct CostWeights;

//! One term of eq. 2, declared once.
struct CostTermInfo {
  CostTermId id;
  const char* name;      //!< YAML weight key, sweep-grid key, log suffix ("costs.<name>")
  double CostWeights::*weight;  //!< its weight in a CostWeights
  const char* equation;  //!< where the paper defines it
  const char* meaning;   //!< one line for docs and --help
};

struct CostWeights {
  double goal = 40.0, path = 20.0, head = 30.0, look = 10.0, clear = 0.0, face = 0.0;
  double operator[](CostTermId id) const;
  double& operator[](CostTermId id);
  //! The weights in CostTermId order.
  std::array<double, kCostTermCount> as_array() const;
  //! Paper baseline Standard weights (section III-C): 40, 20, 30, 10, 0, 0.
  static CostWeights standard_baseline() { return {}; }
  //! Agile default: w_path = 0 (section III-E) and clearance and facing on.
  static CostWeights agile_default() { return {40.0, 0.0, 0.0, 10.0, 1.0, 10.0}; }
  std::vector<std::string> validate(const std::string& prefix) const;
};

//! The terms in CostTermId order (eq. 2 sums them in this order).
inline constexpr std::array<CostTermInfo, kCostTermCount> kCostTerms{{
    {CostTermId::Goal, "goal", &CostWeights::goal, "eq. 3", "distance of the rollout's end to the local goal [m]"},
    {CostTermId::Path, "path", &CostWeights::path, "eq. 4", "closest distance of the rollout to the global path [m]"},
    {CostTermId::Head, "head", &CostWeights::head, "eq. 5", "end orientation's angle to the local goal's [rad]"},
    {CostTermId::Look, "look", &CostWeights::look, "eq. 6", "angle of the camera axis to the look-ahead point [rad]"},
    {CostTermId::Clear, "clear", &CostWeights::clear, "eq. 7", "sum of 1/d^2 to the unknown obstacles within r_field"},
    {CostTermId::Face, "face", &CostWeights::face, "eq. 8", "-cos of the camera axis to the unknown obstacles"},
}};

inline std::array<double, kCostTermCount> CostWeights::as_array() const {
  std::array<double, kCostTermCount> a{};
  for (std::size_t i = 0; i < kCostTerms.size(); ++i) a[i] = this->*kCostTerms[i].weight;
  return a;
}

const char* to_string(CostTermId id);
//! The term called `name` (kCostTerms[i].name), or nullptr.
const CostTermInfo* find_cost_term(std::string_view name);

}  // namespace omnidwa
