#include "omnidwa/experiments/sweep_result.hpp"

namespace omnidwa::experiments {

double ConfigResult::success_rate() const {
  if (trials.empty()) return 0.0;
  int s = 0;
  for (const auto& t : trials) s += t.result.outcome == sim::Outcome::Success;
  return static_cast<double>(s) / static_cast<double>(trials.size());
}

bool SweepResult::has_agile_axes() const {
  for (const auto& a : axes)
    if (a.rfind("agile.", 0) == 0) return true;
  return false;
}

}  // namespace omnidwa::experiments
