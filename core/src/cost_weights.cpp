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
  return config::range_problems(*this, prefix);
}


}  // namespace omnidwa
