#include "omnidwa/facing_rule.hpp"
#include "omnidwa/config/reactive_settings.hpp"

#include <algorithm>
#include <cmath>

#include "omnidwa/validation.hpp"

namespace omnidwa {

const char* to_string(FacingRule r) {
  switch (r) {
    case FacingRule::Paper: return "paper";
    case FacingRule::Relevant: return "relevant";
  }
  return "?";
}

std::vector<std::string> FacingParams::validate() const { return config::range_problems(*this, "facing"); }

double braking_reach_m(const Vec3& v, const Limits& limits, double margin_m) {
  const double a = std::min({limits.acceleration_max[0], limits.acceleration_max[1], limits.acceleration_max[2]});
  return (a > 0.0 ? v.squaredNorm() / (2.0 * a) : 0.0) + margin_m;
}

const DistanceQuery* RelevantObstacles::update(const DistanceQuery& all, const RelevanceTest& test) {
  scratch_.clear();
  for (const Vec3& o : all.points())
    if (is_relevant(o, test)) scratch_.push_back(o);
  if (scratch_.size() == all.size()) return nullptr;
  if (!query_ || query_->points() != scratch_) {
    query_ = std::make_unique<KdTreeMap>(scratch_);
    ++rebuilds_;
  }
  return query_.get();
}

}  // namespace omnidwa
