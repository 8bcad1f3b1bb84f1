#include "omnidwa/sim/sweep.hpp"
#include "omnidwa/validation.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <stdexcept>

namespace omnidwa::sim {
namespace {

constexpr const char* kTerms[kCostTermCount] = {"goal", "path", "head", "look", "clear", "face"};
constexpr std::size_t kMaxAxisValues = 10000;
constexpr std::size_t kMaxConfigs = 1000000;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\n')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

//! Canonical rank of a key: 0..5 Standard terms, 6..11 Agile terms, -1 unknown.
int key_rank(std::string_view key) {
  int offset = 0;
  if (key.substr(0, 9) == "standard.") key.remove_prefix(9);
  else if (key.substr(0, 6) == "agile.") key.remove_prefix(6), offset = kCostTermCount;
  for (int t = 0; t < kCostTermCount; ++t)
    if (key == kTerms[t]) return offset + t;
  return -1;
}

std::string canonical_key(int rank) {
  return rank < kCostTermCount ? std::string(kTerms[rank]) : std::string("agile.") + kTerms[rank - kCostTermCount];
}

std::string valid_keys() {
  std::string s;
  for (int r = 0; r < 2 * kCostTermCount; ++r) s += (r ? ", " : "") + canonical_key(r);
  return s;
}

double parse_number(std::string_view s, std::string_view token) {
  const std::string str(trim(s));
  char* end = nullptr;
  errno = 0;
  const double v = str.empty() ? 0.0 : std::strtod(str.c_str(), &end);
  if (str.empty() || end != str.c_str() + str.size() || errno == ERANGE || !std::isfinite(v))
    throw std::invalid_argument("grid: token '" + std::string(token) + "': '" + str + "' is not a finite number");
  return v;
}

double round9(double v) {
  const double r = std::round(v * 1e9) / 1e9;
  return r == 0.0 ? 0.0 : r;  // no -0
}

double& weight_ref(CostWeights& w, int term) {
  switch (term) {
    case 0: return w.goal;
    case 1: return w.path;
    case 2: return w.head;
    case 3: return w.look;
    case 4: return w.clear;
    default: return w.face;
  }
}

io::Json weights_json(const CostWeights& w) {
  io::Json j;
  const auto a = w.as_array();
  for (int t = 0; t < kCostTermCount; ++t) j.set(kTerms[t], a[t]);
  return j;
}

CostWeights weights_from_json(const io::Json& j) {
  CostWeights w;
  for (int t = 0; t < kCostTermCount; ++t) weight_ref(w, t) = j.get_double(kTerms[t]);
  return w;
}

io::Json pct_json(const std::array<double, kCostTermCount>& a) {
  io::Json j;
  for (int t = 0; t < kCostTermCount; ++t) j.set(kTerms[t], a[t]);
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

bool same_grading(const GradingWeights& a, const GradingWeights& b) {
  return a.name == b.name && a.cross_track == b.cross_track && a.heading == b.heading && a.distance == b.distance &&
         a.lookahead == b.lookahead && a.cross_track_ref_m == b.cross_track_ref_m &&
         a.heading_ref_deg == b.heading_ref_deg && a.lookahead_ref_deg == b.lookahead_ref_deg &&
         a.collision_penalty == b.collision_penalty;
}

void add_relative(const CostWeights& w, std::array<double, kCostTermCount>& acc) {
  const auto a = w.as_array();
  double sum = 0.0;
  for (double x : a) sum += x;
  if (!(sum > 0.0)) return;
  for (int t = 0; t < kCostTermCount; ++t) acc[t] += 100.0 * a[t] / sum;
}

}  // namespace

std::size_t WeightGrid::product_size() const {
  std::size_t n = 1;
  for (const auto& a : axes) n *= a.values.size();
  return axes.empty() ? 0 : n;
}

WeightGrid parse_weight_grid(std::string_view text) {
  struct Parsed {
    int rank;
    std::string spec;
    std::vector<double> values;
  };
  std::vector<Parsed> parsed;
  if (trim(text).empty()) throw std::invalid_argument("grid: empty (expected e.g. goal=10:50:10,head=0:40:10)");
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = text.find(',', pos);
    const std::string_view raw = text.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos);
    pos = comma == std::string_view::npos ? text.size() + 1 : comma + 1;
    const std::string_view token = trim(raw);
    if (token.empty()) throw std::invalid_argument("grid: empty token (two commas in a row, or a trailing comma) in '" + std::string(text) + "'");
    const std::size_t eq = token.find('=');
    if (eq == std::string_view::npos)
      throw std::invalid_argument("grid: token '" + std::string(token) + "': expected KEY=start:stop:step or KEY=value");
    const std::string_view key = trim(token.substr(0, eq));
    const std::string_view spec = trim(token.substr(eq + 1));
    const int rank = key_rank(key);
    if (rank < 0)
      throw std::invalid_argument("grid: token '" + std::string(token) + "': unknown weight '" + std::string(key) +
                                  "' (valid: " + valid_keys() + ")");
    for (const auto& p : parsed)
      if (p.rank == rank)
        throw std::invalid_argument("grid: token '" + std::string(token) + "': weight '" + canonical_key(rank) + "' given twice");
    std::vector<std::string_view> parts;
    for (std::size_t s = 0;;) {
      const std::size_t c = spec.find(':', s);
      parts.push_back(spec.substr(s, c == std::string_view::npos ? std::string_view::npos : c - s));
      if (c == std::string_view::npos) break;
      s = c + 1;
    }
    std::vector<double> values;
    if (parts.size() == 1) {
      values.push_back(round9(parse_number(parts[0], token)));
    } else if (parts.size() == 3) {
      const double start = parse_number(parts[0], token), stop = parse_number(parts[1], token),
                   step = parse_number(parts[2], token);
      if (!(step > 0.0)) throw std::invalid_argument("grid: token '" + std::string(token) + "': step must be > 0");
      if (stop < start) throw std::invalid_argument("grid: token '" + std::string(token) + "': stop < start");
      const double count = std::floor((stop - start) / step + 1e-9) + 1.0;
      if (count > static_cast<double>(kMaxAxisValues))
        throw std::invalid_argument("grid: token '" + std::string(token) + "': more than " + std::to_string(kMaxAxisValues) + " values");
      for (int i = 0; i < static_cast<int>(count); ++i) values.push_back(round9(start + i * step));
    } else {
      throw std::invalid_argument("grid: token '" + std::string(token) + "': expected start:stop:step or one value");
    }
    for (double v : values)
      if (v < 0.0) throw std::invalid_argument("grid: token '" + std::string(token) + "': weights must be >= 0");
    parsed.push_back({rank, std::string(spec), std::move(values)});
  }
  std::sort(parsed.begin(), parsed.end(), [](const auto& a, const auto& b) { return a.rank < b.rank; });
  WeightGrid g;
  double total = 1.0;
  for (auto& p : parsed) {
    total *= static_cast<double>(p.values.size());
    if (!g.text.empty()) g.text += ',';
    g.text += canonical_key(p.rank) + "=" + p.spec;
    g.axes.push_back({canonical_key(p.rank), std::move(p.values)});
  }
  if (total > static_cast<double>(kMaxConfigs))
    throw std::invalid_argument("grid: '" + g.text + "' has more than " + std::to_string(kMaxConfigs) + " configurations");
  return g;
}

std::vector<SweepConfig> enumerate_grid(const WeightGrid& grid, const PlannerConfig& base) {
  std::vector<SweepConfig> out;
  const std::size_t n = grid.product_size();
  std::vector<int> ranks;
  for (const auto& a : grid.axes) {
    const int r = key_rank(a.key);
    if (r < 0 || a.values.empty()) throw std::invalid_argument("grid: bad axis '" + a.key + "'");
    ranks.push_back(r);
  }
  for (std::size_t flat = 0; flat < n; ++flat) {
    SweepConfig c;
    c.standard = base.standard;
    c.agile = base.agile;
    c.values.resize(grid.axes.size());
    std::size_t rest = flat;
    for (std::size_t k = grid.axes.size(); k-- > 0;) {  // last axis fastest
      const auto& vals = grid.axes[k].values;
      c.values[k] = vals[rest % vals.size()];
      rest /= vals.size();
    }
    for (std::size_t k = 0; k < ranks.size(); ++k) {
      CostWeights& w = ranks[k] < kCostTermCount ? c.standard : c.agile;
      weight_ref(w, ranks[k] % kCostTermCount) = c.values[k];
    }
    double sum = 0.0;
    for (double x : c.standard.as_array()) sum += x;
    if (!(sum > 0.0)) continue;
    c.index = static_cast<int>(out.size());
    out.push_back(std::move(c));
  }
  return out;
}

Shard parse_shard(std::string_view text) {
  const std::string t(trim(text));
  const auto slash = t.find('/');
  auto bad = [&]() { return std::invalid_argument("shard: '" + t + "': expected K/M with 1 <= K <= M (e.g. 3/8)"); };
  if (slash == std::string::npos) throw bad();
  auto to_int = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 9) throw bad();
    return std::stoi(s);
  };
  Shard s{to_int(t.substr(0, slash)), to_int(t.substr(slash + 1))};
  if (s.count < 1 || s.index < 1 || s.index > s.count) throw bad();
  return s;
}

std::vector<std::string> SweepOptions::validate() const {
  std::vector<std::string> p;
  if (grid.axes.empty()) p.push_back("sweep.grid: no axes");
  if (trials_per_config < 1) p.push_back("sweep.trials_per_config must be >= 1, got " + std::to_string(trials_per_config));
  if (jobs < 1) p.push_back("sweep.jobs must be >= 1, got " + std::to_string(jobs));
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) p.push_back("sweep.shard must be K/M with 1 <= K <= M, got " + shard.text());
  if (gradings.empty()) p.push_back("sweep.gradings: at least one grading");
  for (const auto& g : gradings)
    for (const auto& e : g.validate()) p.push_back(e);
  if (!(top_fraction > 0.0 && top_fraction <= 1.0)) p.push_back("sweep.top_fraction must be in (0, 1], got " + std::to_string(top_fraction));
  return p;
}

double ConfigResult::success_rate() const {
  if (trials.empty()) return 0.0;
  int s = 0;
  for (const auto& t : trials) s += t.result.outcome == Outcome::Success;
  return static_cast<double>(s) / static_cast<double>(trials.size());
}

bool SweepResult::has_agile_axes() const {
  for (const auto& a : axes)
    if (a.rfind("agile.", 0) == 0) return true;
  return false;
}

void rank_sweep(SweepResult& r, const std::vector<GradingWeights>& gradings) {
  r.rankings.clear();
  const int n = static_cast<int>(r.configs.size());
  for (const auto& g : gradings) {
    throw_if_invalid(g.validate(), "grading '" + g.name + "'");
    SweepRanking k;
    k.grading = g;
    k.grades.resize(r.configs.size());
    for (int i = 0; i < n; ++i) {
      const auto& trials = r.configs[i].trials;
      double sum = 0.0;
      for (const auto& t : trials) sum += grade_trial(t.graded(), g);
      k.grades[i] = trials.empty() ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(trials.size());
    }
    std::vector<int> pos(n);
    for (int i = 0; i < n; ++i) pos[i] = i;
    std::sort(pos.begin(), pos.end(), [&](int a, int b) {
      const double ga = k.grades[a], gb = k.grades[b];
      const bool na = std::isnan(ga), nb = std::isnan(gb);
      if (na != nb) return nb;  // NaN (no trials) last
      if (!na && ga != gb) return ga < gb;
      return r.configs[a].config.index < r.configs[b].config.index;
    });
    for (int p : pos) k.order.push_back(r.configs[p].config.index);
    k.top_count = n == 0 ? 0 : std::clamp(static_cast<int>(std::floor(r.top_fraction * n + 1e-9)), 1, n);
    for (int i = 0; i < k.top_count; ++i) {
      add_relative(r.configs[pos[i]].config.standard, k.top_relative_standard_pct);
      add_relative(r.configs[pos[i]].config.agile, k.top_relative_agile_pct);
    }
    for (int t = 0; t < kCostTermCount && k.top_count > 0; ++t) {
      k.top_relative_standard_pct[t] /= k.top_count;
      k.top_relative_agile_pct[t] /= k.top_count;
    }
    r.rankings.push_back(std::move(k));
  }
}

SweepResult run_sweep(const ScenarioSpec& spec, const SweepOptions& o, const std::function<void(int, int)>& progress,
                      const TrialOptions& per_trial_options) {
  throw_if_invalid(o.validate(), "sweep");
  throw_if_invalid(spec.validate(), "scenario '" + spec.name + "'");
  const std::vector<SweepConfig> all = enumerate_grid(o.grid, spec.planner);
  SweepResult r;
  r.scenario = spec.name;
  r.scenario_file = spec.file.empty() ? std::string() : std::filesystem::absolute(spec.file).lexically_normal().string();
  r.grid = o.grid.text;
  for (const auto& a : o.grid.axes) r.axes.push_back(a.key);
  r.trials_per_config = o.trials_per_config;
  r.base_seed = o.base_seed;
  r.shard = o.shard;
  r.total_configs = static_cast<int>(all.size());
  r.top_fraction = o.top_fraction;
  for (const auto& c : all)
    if (o.shard.contains(c.index)) r.configs.push_back({c, {}});
  std::vector<ScenarioSpec> specs;
  specs.reserve(r.configs.size());
  for (const auto& c : r.configs) {
    ScenarioSpec s = spec;
    s.planner.standard = c.config.standard;
    s.planner.agile = c.config.agile;
    specs.push_back(std::move(s));
  }
  std::vector<TrialTask> tasks;
  for (std::size_t c = 0; c < specs.size(); ++c)
    for (int t = 0; t < o.trials_per_config; ++t) tasks.push_back({&specs[c], t, trial_seed(o.base_seed, t), {}});
  TrialOptions opt = per_trial_options;
  opt.out_dir.clear();
  std::vector<TrialRecord> records = run_trial_tasks(tasks, o.jobs, progress, opt);
  for (std::size_t i = 0; i < records.size(); ++i)
    r.configs[i / static_cast<std::size_t>(o.trials_per_config)].trials.push_back(std::move(records[i]));
  rank_sweep(r, o.gradings);
  return r;
}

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
        const int rank = key_rank(key);
        if (rank < 0) throw std::runtime_error("axes: unknown weight '" + key + "'");
        CostWeights& w = rank < kCostTermCount ? c.config.standard : c.config.agile;
        c.config.values.push_back(weight_ref(w, rank % kCostTermCount));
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

SweepResult merge_sweeps(std::vector<SweepResult> shards, const std::vector<std::string>& sources, bool allow_partial) {
  if (shards.empty()) throw std::runtime_error("merge: no input files");
  auto name = [&](std::size_t i) { return i < sources.size() ? sources[i] : "input " + std::to_string(i + 1); };
  const SweepResult& a = shards.front();
  std::vector<GradingWeights> gradings;
  for (const auto& k : a.rankings) gradings.push_back(k.grading);
  std::set<int> shard_ids;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const SweepResult& b = shards[i];
    auto differ = [&](const std::string& field, const std::string& va, const std::string& vb) {
      return std::runtime_error("merge: " + name(i) + ": " + field + " is " + vb + ", but " + name(0) + " has " + va +
                                " (not shards of the same sweep)");
    };
    if (b.scenario != a.scenario) throw differ("scenario", a.scenario, b.scenario);
    if (b.grid != a.grid) throw differ("grid", a.grid, b.grid);
    if (b.trials_per_config != a.trials_per_config)
      throw differ("trials_per_config", std::to_string(a.trials_per_config), std::to_string(b.trials_per_config));
    if (b.base_seed != a.base_seed) throw differ("base_seed", std::to_string(a.base_seed), std::to_string(b.base_seed));
    if (b.shard.count != a.shard.count) throw differ("shard count", std::to_string(a.shard.count), std::to_string(b.shard.count));
    if (b.total_configs != a.total_configs)
      throw differ("total_configs", std::to_string(a.total_configs), std::to_string(b.total_configs));
    if (b.top_fraction != a.top_fraction) throw differ("top_fraction", std::to_string(a.top_fraction), std::to_string(b.top_fraction));
    bool same = b.rankings.size() == gradings.size();
    for (std::size_t k = 0; same && k < gradings.size(); ++k) same = same_grading(b.rankings[k].grading, gradings[k]);
    if (!same) throw differ("the gradings", "other ones", "different ones");
    if (!shard_ids.insert(b.shard.index).second)
      throw std::runtime_error("merge: " + name(i) + ": shard " + b.shard.text() + " given twice");
  }
  SweepResult m = a;
  m.configs.clear();
  std::set<int> seen;
  for (std::size_t i = 0; i < shards.size(); ++i)
    for (auto& c : shards[i].configs) {
      if (!seen.insert(c.config.index).second)
        throw std::runtime_error("merge: " + name(i) + ": configuration " + std::to_string(c.config.index) + " appears twice");
      m.configs.push_back(std::move(c));
    }
  std::sort(m.configs.begin(), m.configs.end(), [](const auto& x, const auto& y) { return x.config.index < y.config.index; });
  if (!m.complete() && !allow_partial) {
    std::string missing;
    for (int k = 1; k <= a.shard.count; ++k)
      if (!shard_ids.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(a.shard.count);
    throw std::runtime_error("merge: " + std::to_string(m.configs.size()) + " of " + std::to_string(m.total_configs) +
                             " configurations present; missing shard(s): " + (missing.empty() ? "(none; incomplete shard files)" : missing));
  }
  m.shard = {1, 1};
  rank_sweep(m, gradings);
  return m;
}

}  // namespace omnidwa::sim
