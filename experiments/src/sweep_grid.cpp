#include "omnidwa/experiments/sweep_grid.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace omnidwa::experiments {
namespace {

constexpr std::size_t kMaxAxisValues = 10000;
constexpr std::size_t kMaxConfigs = 1000000;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\n')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

//! The key of canonical rank r (WeightKey::rank()).
WeightKey key_of_rank(int r) {
  return {r >= kCostTermCount, static_cast<CostTermId>(r % kCostTermCount)};
}

std::string valid_keys() {
  std::string s;
  for (int r = 0; r < 2 * kCostTermCount; ++r) s += (r ? ", " : "") + key_of_rank(r).text();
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

}  // namespace

std::string WeightKey::text() const {
  const std::string name = kCostTerms[static_cast<std::size_t>(term)].name;
  return agile ? "agile." + name : name;
}

std::optional<WeightKey> parse_weight_key(std::string_view key) {
  bool agile = false;
  if (key.substr(0, 9) == "standard.") key.remove_prefix(9);
  else if (key.substr(0, 6) == "agile.") key.remove_prefix(6), agile = true;
  if (const CostTermInfo* t = find_cost_term(key)) return WeightKey{agile, t->id};
  return std::nullopt;
}

std::size_t WeightGrid::product_size() const {
  std::size_t n = 1;
  for (const auto& a : axes) n *= a.values.size();
  return axes.empty() ? 0 : n;
}

WeightGrid parse_weight_grid(std::string_view text) {
  struct Parsed {
    WeightKey key;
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
    const std::optional<WeightKey> wk = parse_weight_key(key);
    if (!wk)
      throw std::invalid_argument("grid: token '" + std::string(token) + "': unknown weight '" + std::string(key) +
                                  "' (valid: " + valid_keys() + ")");
    for (const auto& p : parsed)
      if (p.key.rank() == wk->rank())
        throw std::invalid_argument("grid: token '" + std::string(token) + "': weight '" + wk->text() + "' given twice");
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
    parsed.push_back({*wk, std::string(spec), std::move(values)});
  }
  std::sort(parsed.begin(), parsed.end(), [](const auto& a, const auto& b) { return a.key.rank() < b.key.rank(); });
  WeightGrid g;
  double total = 1.0;
  for (auto& p : parsed) {
    total *= static_cast<double>(p.values.size());
    if (!g.text.empty()) g.text += ',';
    g.text += p.key.text() + "=" + p.spec;
    g.axes.push_back({p.key.text(), std::move(p.values)});
  }
  if (total > static_cast<double>(kMaxConfigs))
    throw std::invalid_argument("grid: '" + g.text + "' has more than " + std::to_string(kMaxConfigs) + " configurations");
  return g;
}

std::vector<SweepConfig> enumerate_grid(const WeightGrid& grid, const PlannerConfig& base) {
  std::vector<SweepConfig> out;
  const std::size_t n = grid.product_size();
  std::vector<WeightKey> keys;
  for (const auto& a : grid.axes) {
    const std::optional<WeightKey> k = parse_weight_key(a.key);
    if (!k || a.values.empty()) throw std::invalid_argument("grid: bad axis '" + a.key + "'");
    keys.push_back(*k);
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
    for (std::size_t k = 0; k < keys.size(); ++k) keys[k].in(c.standard, c.agile) = c.values[k];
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

}  // namespace omnidwa::experiments
