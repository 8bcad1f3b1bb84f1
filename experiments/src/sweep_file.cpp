#include "omnidwa/experiments/sweep_file.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <optional>
#include <stdexcept>

#include "omnidwa/experiments/sweep_grid.hpp"
#include "omnidwa/experiments/sweep_ranking.hpp"

namespace omnidwa::experiments {
namespace {

io::Json weights_json(const CostWeights& w) {
  io::Json j;
  for (const auto& t : kCostTerms) j.set(t.name, w[t.id]);
  return j;
}

CostWeights weights_from_json(const io::Json& j) {
  CostWeights w;
  for (const auto& t : kCostTerms) w[t.id] = j.get_double(t.name);
  return w;
}

io::Json pct_json(const std::array<double, kCostTermCount>& a) {
  io::Json j;
  for (const auto& t : kCostTerms) j.set(t.name, a[static_cast<std::size_t>(t.id)]);
  return j;
}

io::Json grading_json(const GradingWeights& g) {
  io::Json j;
  j.set("name", g.name);
  j.set("cross_track", g.cross_track).set("heading", g.heading).set("distance", g.distance);
  j.set("lookahead", g.lookahead).set("cross_track_ref_m", g.cross_track_ref_m);
  j.set("heading_ref_deg", g.heading_ref_deg).set("lookahead_ref_deg", g.lookahead_ref_deg);
  j.set("collision_penalty", g.collision_penalty);
  return j;
}

GradingWeights grading_from_json(const io::Json& j) {
  GradingWeights g;
  g.name = j.get_string("name");
  g.cross_track = j.get_double("cross_track");
  g.heading = j.get_double("heading");
  g.distance = j.get_double("distance");
  g.lookahead = j.get_double("lookahead");
  g.cross_track_ref_m = j.get_double("cross_track_ref_m");
  g.heading_ref_deg = j.get_double("heading_ref_deg");
  g.lookahead_ref_deg = j.get_double("lookahead_ref_deg");
  g.collision_penalty = j.get_double("collision_penalty");
  return g;
}

// An int-sized integer (a larger one must not wrap into a valid-looking value).
int int_of(const io::Json& j, std::string_view key) {
  const std::int64_t v = j.get_int(key);
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw std::runtime_error("'" + std::string(key) + "' = " + std::to_string(v) + " is out of range");
  return static_cast<int>(v);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// What a result file must hold to be one shard of one sweep (docs/reliability.md): every
// check names the configuration and the field. Rankings are recomputed afterwards.
void check_consistency(const SweepResult& r) {
  if (r.shard.count < 1) throw std::runtime_error("shard.count must be >= 1, got " + std::to_string(r.shard.count));
  if (r.shard.index < 1 || r.shard.index > r.shard.count)
    throw std::runtime_error("shard.index must be in [1, shard.count = " + std::to_string(r.shard.count) + "], got " +
                             std::to_string(r.shard.index));
  if (r.trials_per_config < 1)
    throw std::runtime_error("trials_per_config must be >= 1, got " + std::to_string(r.trials_per_config));
  if (!(r.top_fraction > 0.0 && r.top_fraction <= 1.0))
    throw std::runtime_error("top_fraction must be in (0, 1], got " + num(r.top_fraction));
  const WeightGrid grid = parse_weight_grid(r.grid);
  if (r.total_configs < 1 || static_cast<std::size_t>(r.total_configs) > grid.product_size())
    throw std::runtime_error("total_configs must be in [1, " + std::to_string(grid.product_size()) + "] (the grid '" + r.grid +
                             "' has that many points), got " + std::to_string(r.total_configs));
  if (r.axes.size() != grid.axes.size())
    throw std::runtime_error("axes: " + std::to_string(r.axes.size()) + " given, the grid '" + r.grid + "' has " +
                             std::to_string(grid.axes.size()));
  for (std::size_t a = 0; a < grid.axes.size(); ++a)
    if (r.axes[a] != grid.axes[a].key)
      throw std::runtime_error("axes[" + std::to_string(a) + "] is '" + r.axes[a] + "', the grid '" + r.grid + "' has '" +
                               grid.axes[a].key + "'");
  std::set<std::vector<double>> seen_values;
  const ConfigResult* first = nullptr;
  for (const auto& c : r.configs) {
    const std::string what = "configs: configuration " + std::to_string(c.config.index);
    if (c.config.index < 0 || c.config.index >= r.total_configs)
      throw std::runtime_error(what + ": index beyond total_configs " + std::to_string(r.total_configs));
    if (c.config.index % r.shard.count != r.shard.index - 1)
      throw std::runtime_error(what + " does not belong to shard " + r.shard.text() + " (index % " +
                               std::to_string(r.shard.count) + " must be " + std::to_string(r.shard.index - 1) + ")");
    for (const auto* set : {&c.config.standard, &c.config.agile})
      for (const auto& t : kCostTerms)
        if (!std::isfinite((*set)[t.id]) || (*set)[t.id] < 0.0)
          throw std::runtime_error(what + ": weight " + t.name + " must be finite and >= 0, got " + num((*set)[t.id]));
    bool any = false;
    for (const auto& t : kCostTerms) any = any || c.config.standard[t.id] > 0.0;
    if (!any) throw std::runtime_error(what + ": every Standard weight is 0 (a sweep never flies such a configuration)");
    for (std::size_t a = 0; a < grid.axes.size(); ++a) {
      const auto& vals = grid.axes[a].values;
      if (std::find(vals.begin(), vals.end(), c.config.values[a]) == vals.end())
        throw std::runtime_error(what + ": weight " + grid.axes[a].key + " = " + num(c.config.values[a]) +
                                 " is not a value of the grid '" + r.grid + "'");
    }
    if (!seen_values.insert(c.config.values).second)
      throw std::runtime_error(what + ": the same weights as another configuration");
    // Weights off the grid's axes are the scenario's: the same in every configuration.
    if (first == nullptr) first = &c;
    for (const auto& t : kCostTerms)
      for (const bool agile : {false, true}) {
        const std::string key = (agile ? "agile." : "") + std::string(t.name);
        if (std::any_of(grid.axes.begin(), grid.axes.end(), [&](const WeightAxis& x) { return x.key == key; })) continue;
        const double va = (agile ? first->config.agile : first->config.standard)[t.id];
        const double vb = (agile ? c.config.agile : c.config.standard)[t.id];
        if (va != vb)
          throw std::runtime_error(what + ": weight " + key + " = " + num(vb) + " is not on the grid, yet differs from configuration " +
                                   std::to_string(first->config.index) + "'s " + num(va));
      }
    if (c.trials.size() != static_cast<std::size_t>(r.trials_per_config))
      throw std::runtime_error(what + ": " + std::to_string(c.trials.size()) + " trials, trials_per_config is " +
                               std::to_string(r.trials_per_config));
    for (std::size_t k = 0; k < c.trials.size(); ++k)
      for (const auto& f : trial_metric_fields()) {
        const double v = f.get(c.trials[k]);
        if (std::isinf(v) || v < 0.0)
          throw std::runtime_error(what + ", trial " + std::to_string(k) + ": metric " + f.name + " must be >= 0 (or null), got " +
                                   num(v));
      }
  }
}

}  // namespace

io::Json sweep_json(const SweepResult& r) {
  io::Json j;
  j.set("format", "omnidwa-sweep");
  j.set("version", 1);
  j.set("scenario", r.scenario);
  j.set("scenario_file", r.scenario_file);
  j.set("grid", r.grid);
  io::Json axes = io::Json::array();
  for (const auto& a : r.axes) axes.push(io::Json().set("key", a));
  j.set("axes", axes);
  j.set("trials_per_config", r.trials_per_config);
  j.set("base_seed", static_cast<std::int64_t>(r.base_seed));
  j.set("shard.index", r.shard.index);
  j.set("shard.count", r.shard.count);
  j.set("total_configs", r.total_configs);
  j.set("configs_present", r.configs.size());
  j.set("complete", r.complete());
  j.set("top_fraction", r.top_fraction);
  io::Json rankings = io::Json::array();
  for (const auto& k : r.rankings) {
    io::Json e;
    e.set("grading", grading_json(k.grading));
    e.set("top_count", k.top_count);
    io::Json top = io::Json::array();
    for (int i = 0; i < k.top_count; ++i) top.push(static_cast<double>(k.order[i]));
    e.set("top_configs", top);
    e.set("top_relative_percent.standard", pct_json(k.top_relative_standard_pct));
    e.set("top_relative_percent.agile", pct_json(k.top_relative_agile_pct));
    io::Json order = io::Json::array();
    for (int i : k.order) order.push(static_cast<double>(i));
    e.set("order", order);
    rankings.push(e);
  }
  j.set("rankings", rankings);
  io::Json configs = io::Json::array();
  for (std::size_t i = 0; i < r.configs.size(); ++i) {
    const ConfigResult& c = r.configs[i];
    io::Json e;
    e.set("index", c.config.index);
    e.set("values", c.config.values);
    e.set("weights.standard", weights_json(c.config.standard));
    e.set("weights.agile", weights_json(c.config.agile));
    e.set("success_rate", c.success_rate());
    for (const auto& k : r.rankings) e.set("grade." + k.grading.name, k.grades[i]);
    io::Json trials = io::Json::array();
    for (const auto& t : c.trials) trials.push(trial_record_json(t));
    e.set("trials", trials);
    configs.push(e);
  }
  j.set("configs", configs);
  return j;
}

SweepResult sweep_from_json(const io::Json& j, std::string_view source) {
  const std::string src(source);
  try {
    if (!j.has("format") || j.get_string("format") != "omnidwa-sweep")
      throw std::runtime_error("not an omnidwa sweep result (key 'format' is not \"omnidwa-sweep\")");
    if (j.get_int("version") != 1) throw std::runtime_error("unsupported version " + std::to_string(j.get_int("version")));
    SweepResult r;
    r.scenario = j.get_string("scenario");
    r.scenario_file = j.get_string("scenario_file");
    r.grid = j.get_string("grid");
    const io::Json axes = j.get("axes");
    for (std::size_t i = 0; i < axes.size(); ++i) r.axes.push_back(axes.at(i).get_string("key"));
    r.trials_per_config = int_of(j, "trials_per_config");
    if (j.get_int("base_seed") < 0) throw std::runtime_error("base_seed must be >= 0, got " + std::to_string(j.get_int("base_seed")));
    r.base_seed = static_cast<std::uint64_t>(j.get_int("base_seed"));
    r.shard = {int_of(j, "shard.index"), int_of(j, "shard.count")};
    r.total_configs = int_of(j, "total_configs");
    r.top_fraction = j.get_double("top_fraction");
    const io::Json configs = j.get("configs");
    for (std::size_t i = 0; i < configs.size(); ++i) {
      const io::Json e = configs.at(i);
      ConfigResult c;
      c.config.index = int_of(e, "index");
      c.config.standard = weights_from_json(e.get("weights.standard"));
      c.config.agile = weights_from_json(e.get("weights.agile"));
      // The axis values are the weights themselves (io::Json reads no bare array elements).
      for (const auto& key : r.axes) {
        const std::optional<WeightKey> k = parse_weight_key(key);
        if (!k) throw std::runtime_error("axes: unknown weight '" + key + "'");
        c.config.values.push_back(k->in(c.config.standard, c.config.agile));
      }
      const io::Json trials = e.get("trials");
      for (std::size_t k = 0; k < trials.size(); ++k) c.trials.push_back(trial_record_from_json(trials.at(k)));
      r.configs.push_back(std::move(c));
    }
    std::sort(r.configs.begin(), r.configs.end(), [](const auto& a, const auto& b) { return a.config.index < b.config.index; });
    check_consistency(r);
    std::vector<GradingWeights> gradings;
    const io::Json rankings = j.get("rankings");
    for (std::size_t i = 0; i < rankings.size(); ++i) gradings.push_back(grading_from_json(rankings.at(i).get("grading")));
    rank_sweep(r, gradings);
    return r;
  } catch (const std::exception& e) {
    throw std::runtime_error(src + ": " + e.what());
  }
}

}  // namespace omnidwa::experiments
