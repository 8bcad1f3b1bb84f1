#pragma once
// The table of the objective's terms (eq. 2) and their weights. Every place that needs a
// term's name, key or weight (planner, bounds, sweep grid, scenario reader, log, report)
// derives it from kCostTerms; a new term is one row here plus its maths in cost_terms.cpp.
#include <array>
#include <cstddef>
#include <type_traits>
#include <utility>
#include <string>
#include <string_view>
#include <vector>

namespace omnidwa {

enum class CostTermId : int { Goal = 0, Path, Head, Look, Clear, Face };
inline constexpr int kCostTermCount = 6;

struct CostWeights;

//! What a term's exact form (cost_term(), cost_terms.cpp) reads of a rollout, so when the
//! planner's pruning evaluations (one-pass, best-first) can compute it.
enum class CostTermInput {
  EndPose,         //!< the end pose alone: before the rollout's other poses exist
  Rollout,         //!< every pose of the rollout: once the rollout is generated, before eq. 1
  EndPoseUnknown,  //!< the end pose against O_u: after eq. 1; every term of this kind is
                   //!< computed in one fused pass over O_u (cost_clear_face)
};

//! The lower bound of a term that the planner's pruning uses (cost_bounds.hpp).
enum class CostTermBound {
  EndPose,     //!< from the end pose: the exact term in the one-pass partial sum, its
               //!< vectorised bound in cost_lower_bounds (best-first pass 1)
  None,        //!< 0 (the term is >= 0)
  UnknownSet,  //!< UnknownCostBounds over O_u (cost_term_lower_bound), built once per cycle
};

//! One term of eq. 2, declared once.
struct CostTermInfo {
  CostTermId id;
  const char* name;      //!< YAML weight key, sweep-grid key, log suffix ("costs.<name>")
  double CostWeights::*weight;  //!< its weight in a CostWeights
  const char* equation;  //!< where the paper defines it
  const char* meaning;   //!< one line for docs and --help
  CostTermInput input;   //!< what its exact form reads (when it can be evaluated)
  CostTermBound bound;   //!< its lower bound for pruning
  //! How far below 0 its exact form can round (0: never below 0). The pruning's margin covers
  //! this for every term it skips (bound None or UnknownSet): sum of w * rounding_below_zero.
  double rounding_below_zero;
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
    {CostTermId::Goal, "goal", &CostWeights::goal, "eq. 3", "distance of the rollout's end to the local goal [m]",
     CostTermInput::EndPose, CostTermBound::EndPose, 0.0},
    {CostTermId::Path, "path", &CostWeights::path, "eq. 4", "closest distance of the rollout to the global path [m]",
     CostTermInput::Rollout, CostTermBound::None, 0.0},
    {CostTermId::Head, "head", &CostWeights::head, "eq. 5", "end orientation's angle to the local goal's [rad]",
     CostTermInput::EndPose, CostTermBound::EndPose, 0.0},
    {CostTermId::Look, "look", &CostWeights::look, "eq. 6", "angle of the camera axis to the look-ahead point [rad]",
     CostTermInput::EndPose, CostTermBound::EndPose, 1e-15},
    {CostTermId::Clear, "clear", &CostWeights::clear, "eq. 7", "sum of 1/d^2 to the unknown obstacles within r_field",
     CostTermInput::EndPoseUnknown, CostTermBound::UnknownSet, 0.0},
    {CostTermId::Face, "face", &CostWeights::face, "eq. 8", "-cos of the camera axis to the unknown obstacles",
     CostTermInput::EndPoseUnknown, CostTermBound::UnknownSet, 1e-15},
}};

//! f(std::integral_constant<std::size_t, t>{}) for every term t in CostTermId order, unrolled
//! at compile time (so per-term branches on kCostTerms[t] fold away: the loops over the table
//! compile to the same code as the six terms written out).
template <class F>
constexpr void for_each_cost_term(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f(std::integral_constant<std::size_t, I>{}), ...);
  }(std::make_index_sequence<kCostTermCount>{});
}

//! The index of term `id` in kCostTerms (and in every per-term array).
constexpr std::size_t cost_term_index(CostTermId id) { return static_cast<std::size_t>(id); }

inline std::array<double, kCostTermCount> CostWeights::as_array() const {
  std::array<double, kCostTermCount> a{};
  for (std::size_t i = 0; i < kCostTerms.size(); ++i) a[i] = this->*kCostTerms[i].weight;
  return a;
}

const char* to_string(CostTermId id);
//! The term called `name` (kCostTerms[i].name), or nullptr.
const CostTermInfo* find_cost_term(std::string_view name);

}  // namespace omnidwa
