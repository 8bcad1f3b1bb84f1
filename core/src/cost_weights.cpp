#include "omnidwa/cost_weights.hpp"
#include "omnidwa/config/planner_settings.hpp"

#include <cmath>

#include "omnidwa/validation.hpp"

namespace omnidwa {

static_assert([] {
  for (int i = 0; i < kCostTermCount; ++i)
    if (static_cast<int>(kCostTerms[static_cast<std::size_t>(i)].id) != i) return false;
  return true;
}(), "kCostTerms must list the terms in CostTermId order");

const char* to_string(CostTermId id) {
  const int i = static_cast<int>(id);
  return i >= 0 && i < kCostTermCount ? kCostTerms[static_cast<std::size_t>(i)].name : "?";
}

const CostTermInfo* find_cost_term(std::string_view name) {
  for (const auto& t : kCostTerms)
    if (name == t.name) return &t;
  return nullptr;
}

double CostWeights::operator[](CostTermId id) const { return this->*kCostTerms[static_cast<std::size_t>(id)].weight; }
double& CostWeights::operator[](CostTermId id) { return this->*kCostTerms[static_cast<std::size_t>(id)].weight; }

std::vector<std::string> CostWeights::validate(const std::string& prefix) const {
  std::vector<std::string> p = config::range_problems(*this, prefix);
  bool any = false;
  for (const auto& t : kCostTerms) any = any || this->*t.weight > 0.0;
  // J would be the same for every rollout: the "best" command would be an arbitrary one.
  if (!any) p.push_back(prefix + ": every weight is 0 (J would be constant and the chosen command arbitrary); give one > 0");
  return p;
}


}  // namespace omnidwa
