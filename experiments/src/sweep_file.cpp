#include "omnidwa/experiments/sweep_file.hpp"

#include <algorithm>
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
    r.trials_per_config = static_cast<int>(j.get_int("trials_per_config"));
    r.base_seed = static_cast<std::uint64_t>(j.get_int("base_seed"));
    r.shard = {static_cast<int>(j.get_int("shard.index")), static_cast<int>(j.get_int("shard.count"))};
    r.total_configs = static_cast<int>(j.get_int("total_configs"));
    r.top_fraction = j.get_double("top_fraction");
    const io::Json configs = j.get("configs");
    for (std::size_t i = 0; i < configs.size(); ++i) {
      const io::Json e = configs.at(i);
      ConfigResult c;
      c.config.index = static_cast<int>(e.get_int("index"));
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
