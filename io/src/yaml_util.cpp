#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/validation.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

#include "omnidwa/io/yaml_strict.hpp"

namespace omnidwa::io {

ConfigError::ConfigError(std::string source, int line, const std::string& message)
    : std::runtime_error(format_location(source, line, message)),
      source_(std::move(source)),
      line_(line > 0 ? line : 0) {}

std::string format_location(std::string_view source, int line, std::string_view message) {
  std::string s(source);
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  s += message;
  return s;
}

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string(), 0, "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw ConfigError(file.string(), 0, "error while reading file");
  return s.str();
}

namespace yaml {
namespace {


int line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

bool boundary(std::string_view text, std::size_t at) {
  if (at == text.size()) return true;
  const char c = text[at];
  return c == '.' || c == '[' || c == ':' || c == ' ';
}

// Edit distance with adjacent transpositions (optimal string alignment), for typo hints.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1,
                          d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// Close in spelling, or one is a prefix of the other (a dropped unit suffix: "radius").
bool looks_like_typo(std::string_view written, std::string_view meant) {
  const std::size_t n = std::min(written.size(), meant.size());
  if (n >= 2 && written.substr(0, n) == meant.substr(0, n)) return true;
  return edit_distance(written, meant) <= std::max<std::size_t>(1, meant.size() / 4);
}

Mat3 rpy_deg_to_matrix(double roll_deg, double pitch_deg, double yaw_deg) {
  constexpr double kDeg = kPi / 180.0;
  const Eigen::AngleAxisd rz(yaw_deg * kDeg, Vec3::UnitZ());
  const Eigen::AngleAxisd ry(pitch_deg * kDeg, Vec3::UnitY());
  const Eigen::AngleAxisd rx(roll_deg * kDeg, Vec3::UnitX());
  return (rz * ry * rx).toRotationMatrix();
}

}  // namespace

int YamlDocument::line_for(std::string_view root, std::string_view text) const {
  int best_line = 0;
  std::size_t best_len = 0;
  const std::string prefix = std::string(root) + ".";
  for (const auto& [path, line] : lines_) {
    std::string_view p = path;
    if (p.substr(0, prefix.size()) == prefix) p.remove_prefix(prefix.size());
    else if (p == root) continue;
    if (p.size() >= best_len && text.substr(0, p.size()) == p && boundary(text, p.size())) {
      best_len = p.size();
      best_line = line;
    }
  }
  return best_line;
}

const std::string* YamlDocument::override_origin(std::string_view path, bool or_below) const {
  const std::string* found = nullptr;
  for (const auto& [p, origin] : overrides_) {  // the last override wins
    const bool at_or_above = path.substr(0, p.size()) == p && boundary(path, p.size());
    const bool below = or_below && std::string_view(p).substr(0, path.size()) == path && boundary(p, path.size());
    if (at_or_above || below) found = &origin;
  }
  return found;
}

// ---- Value ---------------------------------------------------------------------------------

Value::Value(YAML::Node node, std::string path, std::shared_ptr<YamlDocument> doc)
    : node_(std::move(node)), path_(std::move(path)), doc_(std::move(doc)) {}

int Value::line() const { return line_of(node_); }

void Value::fail(std::string_view message) const { fail_plain(path_ + ": " + std::string(message)); }

void Value::fail_plain(std::string_view message) const {
  if (const std::string* origin = doc_->override_origin(path_)) throw ConfigError(*origin, 0, std::string(message));
  throw ConfigError(source(), line(), std::string(message));
}

void Value::fail_expected(std::string_view expected) const {
  fail("expected " + std::string(expected) + ", got " + describe());
}

std::string Value::describe() const {
  if (!node_.IsDefined() || node_.IsNull()) return "null";
  if (node_.IsSequence()) return "a sequence of " + std::to_string(node_.size()) + " item(s)";
  if (node_.IsMap()) return "a mapping";
  if (is_quoted_scalar()) return "string \"" + node_.Scalar() + "\"";
  return "'" + node_.Scalar() + "'";
}

bool Value::is_quoted_scalar() const {
  // yaml-cpp tags plain scalars "?", quoted ones "!"; an explicit !!str is also a string.
  return node_.IsScalar() && (node_.Tag() == "!" || node_.Tag() == "tag:yaml.org,2002:str");
}

double Value::as_double() const {
  if (!node_.IsScalar() || is_quoted_scalar()) fail_expected("a finite number");
  std::string_view s = node_.Scalar();
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
    fail_expected("a finite number");
  return v;
}

std::int64_t Value::as_int64() const {
  if (!node_.IsScalar() || is_quoted_scalar()) fail_expected("an integer");
  std::string_view s = node_.Scalar();
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) fail_expected("an integer");
  return v;
}

int Value::as_int() const {
  const std::int64_t v = as_int64();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    fail_expected("an integer in the range of int");
  return static_cast<int>(v);
}

bool Value::as_bool() const {
  if (node_.IsScalar() && !is_quoted_scalar()) {
    const std::string& s = node_.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail_expected("true or false");
}

std::string Value::as_string() const {
  if (!node_.IsScalar()) fail_expected("a string");
  return node_.Scalar();
}

std::string Value::as_one_of(std::initializer_list<std::string_view> choices) const {
  std::string list;
  for (const auto c : choices) list += (list.empty() ? "" : ", ") + std::string(c);
  if (node_.IsScalar()) {
    const std::string& s = node_.Scalar();
    for (const auto c : choices)
      if (s == c) return s;
  }
  fail_expected("one of {" + list + "}");
}

std::string Value::as_one_of(const std::vector<std::string_view>& choices) const {
  std::string list;
  for (const auto c : choices) list += (list.empty() ? "" : ", ") + std::string(c);
  if (node_.IsScalar()) {
    const std::string& s = node_.Scalar();
    for (const auto c : choices)
      if (s == c) return s;
  }
  fail_expected("one of {" + list + "}");
}

std::vector<double> Value::as_doubles() const {
  if (!node_.IsSequence()) fail_expected("a sequence of finite numbers");
  std::vector<double> out;
  out.reserve(node_.size());
  for (const auto& e : as_seq()) out.push_back(e.as_double());
  return out;
}

std::vector<double> Value::as_doubles(std::size_t n) const {
  if (!node_.IsSequence() || node_.size() != n)
    fail_expected("a sequence of " + std::to_string(n) + " finite numbers");
  return as_doubles();
}

Vec3 Value::as_vec3() const {
  if (!node_.IsSequence() || node_.size() != 3) fail_expected("[x, y, z]");
  const auto v = as_doubles();
  return {v[0], v[1], v[2]};
}

Quat Value::as_quat() const {
  if (node_.IsMap()) {
    StrictMap m(*this);
    const Value rpy = m.required("rpy_deg");
    m.finish();
    if (!rpy.is_seq() || rpy.node().size() != 3) rpy.fail_expected("[roll, pitch, yaw] in degrees");
    const auto a = rpy.as_doubles();
    Quat q(rpy_deg_to_matrix(a[0], a[1], a[2]));
    q.normalize();
    return q;
  }
  if (!node_.IsSequence() || node_.size() != 4)
    fail_expected("a quaternion [w, x, y, z] or {rpy_deg: [roll, pitch, yaw]}");
  const auto v = as_doubles();
  Quat q(v[0], v[1], v[2], v[3]);
  const double n = q.norm();
  if (!(std::abs(n - 1.0) <= kQuatNormTolerance))
    fail("expected a unit quaternion [w, x, y, z] (norm within " + format_number(kQuatNormTolerance) +
         " of 1), got [" + format_number(v[0]) + ", " + format_number(v[1]) + ", " + format_number(v[2]) + ", " + format_number(v[3]) +
         "] with norm " + format_number(n));
  q.normalize();
  return q;
}

std::vector<Value> Value::as_seq() const {
  if (!node_.IsSequence()) fail_expected("a sequence");
  std::vector<Value> out;
  out.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) {
    std::string p = path_ + "[" + std::to_string(i) + "]";
    YAML::Node e = node_[i];
    doc_->record(p, line_of(e));
    out.emplace_back(std::move(e), std::move(p), doc_);
  }
  return out;
}

StrictMap Value::as_map() const { return StrictMap(*this); }

// ---- StrictMap -----------------------------------------------------------------------------

StrictMap::StrictMap(const Value& map) : map_(map) {
  if (!map.is_map()) map.fail("expected a mapping, got " + map.describe());
  for (const auto kv : map.node()) {  // by value: yaml-cpp iterators yield temporaries
    const YAML::Node k = kv.first;
    const int kline = line_of(k);
    if (!k.IsScalar())
      throw ConfigError(map.source(), kline,
                        "keys of '" + map.path() + "' must be plain strings, got a " +
                            (k.IsMap() ? "mapping" : k.IsSequence() ? "sequence" : "null") +
                            " key");
    for (const auto& e : entries_)
      if (e.key == k.Scalar())
        throw ConfigError(map.source(), kline,
                          "duplicate key '" + e.key + "' in '" + map.path() + "' (first at line " +
                              std::to_string(e.line) + ")");
    entries_.push_back({k.Scalar(), kline, kv.second});
  }
}

const StrictMap::Entry* StrictMap::find(std::string_view key) const {
  for (const auto& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

void StrictMap::know(std::string_view key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
}

std::optional<Value> StrictMap::optional(std::string_view key) {
  know(key);
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  std::string p = map_.path() + "." + std::string(key);
  // A null value has no mark of its own in yaml-cpp; fall back to the key's line.
  const int l = line_of(e->value) > 0 ? line_of(e->value) : e->line;
  map_.document()->record(p, l);
  return Value(e->value, std::move(p), map_.document());
}

Value StrictMap::required(std::string_view key) {
  auto v = optional(key);
  if (v) return *std::move(v);
  std::string msg = map_.path() + ": missing required key '" + std::string(key) + "'";
  // A misspelt required key shows up as missing; point at the likely misspelling (a key not
  // asked for so far that is close to `key`).
  for (const auto& e : entries_)
    if (std::find(known_.begin(), known_.end(), e.key) == known_.end() &&
        looks_like_typo(e.key, key))
      throw ConfigError(map_.source(), e.line,
                        msg + " (is '" + e.key + "' on this line a misspelling?)");
  throw ConfigError(map_.source(), map_.line(), msg);
}

bool StrictMap::has(std::string_view key) {
  know(key);
  return find(key) != nullptr;
}

void StrictMap::ignore(std::string_view key) { know(key); }

void StrictMap::finish() const {
  std::string allowed;
  for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
  std::string msg;
  int first_line = 0;
  for (const auto& e : entries_) {
    if (std::find(known_.begin(), known_.end(), e.key) != known_.end()) continue;
    std::string hint;
    for (const auto& k : known_)
      if (looks_like_typo(e.key, k)) {
        hint = "did you mean '" + k + "'? ";
        break;
      }
    std::string m = "unknown key '" + e.key + "' in '" + map_.path() + "' (" + hint +
                    "allowed: " + (allowed.empty() ? "none" : allowed) + ")";
    if (const std::string* origin = map_.document()->override_origin(map_.path() + "." + e.key, true))
      throw ConfigError(*origin, 0, m);
    if (msg.empty()) {
      first_line = e.line;
      msg = std::move(m);
    } else {
      msg += "\n" + format_location(map_.source(), e.line, m);
    }
  }
  if (!msg.empty()) throw ConfigError(map_.source(), first_line, msg);
}

std::vector<std::string> StrictMap::keys() const {
  std::vector<std::string> k;
  for (const auto& e : entries_) k.push_back(e.key);
  return k;
}

// ---- documents -----------------------------------------------------------------------------

namespace {

// The 1-based line of a second document's marker ("---" after content, or content after
// "..."), 0 when the text holds one document. Document markers are only markers at column 0.
int second_document_line(std::string_view text) {
  bool content = false, ended = false;
  int line = 0;
  for (std::size_t pos = 0; pos <= text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    const bool start = l.substr(0, 3) == "---" && (l.size() == 3 || l[3] == ' ' || l[3] == '\t');
    const bool stop = l.substr(0, 3) == "..." && (l.size() == 3 || l[3] == ' ' || l[3] == '\t');
    if (start) {
      if (content || ended) return line;
      continue;
    }
    if (stop) {
      ended = true;
      continue;
    }
    const std::size_t first = l.find_first_not_of(" \t");
    if (first == std::string_view::npos || l[first] == '#') continue;
    if (ended) return line;
    content = true;
    if (end == text.size()) break;
  }
  return 0;
}

}  // namespace

Value parse_document(std::string_view text, std::string_view source, std::string root) {
  std::vector<YAML::Node> docs;
  // One document only, read with YAML::Load: yaml-cpp 0.7's LoadAll loops for ever, allocating,
  // on a stray ',' at the top level (yaml-cpp issue #1040, fixed upstream by PR #1319; found by
  // fuzz_vehicle_yaml), so the second document is found by its marker line instead.
  if (const int line = second_document_line(text); line > 0)
    throw ConfigError(std::string(source), line, "expected one YAML document, found 2 or more (a second one begins at this '---' or '...' line)");
  try {
    docs = {YAML::Load(std::string(text))};
  } catch (const YAML::Exception& e) {
    throw ConfigError(std::string(source), e.mark.line >= 0 ? e.mark.line + 1 : 0,
                      "YAML syntax error" +
                          (e.mark.column >= 0 ? " at column " + std::to_string(e.mark.column + 1)
                                              : std::string()) +
                          ": " + e.msg);
  }
  if (docs.empty() || docs[0].IsNull())
    throw ConfigError(std::string(source), 0, "empty document, expected a mapping");
  if (docs.size() > 1)
    throw ConfigError(std::string(source), line_of(docs[1]),
                      "expected one YAML document, found " + std::to_string(docs.size()));
  auto doc = std::make_shared<YamlDocument>(std::string(source));
  doc->record(root, line_of(docs[0]));
  Value v(docs[0], std::move(root), std::move(doc));
  if (!v.is_map()) v.fail("expected a mapping at the top level, got " + v.describe());
  return v;
}

Override Override::parse(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw ConfigError("--set " + std::string(text), 0, "expected KEY=VALUE with KEY a dotted path such as planner.sampler.samples");
  return {std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

namespace {

// Sets o.key in the tree `top` (the document's root mapping, path `root`), creating mappings on
// its way; with if_absent, leaves a key the tree already holds alone.
void apply_override(Value& v, const std::string& root, const Override& o, bool if_absent) {
  YAML::Node top = v.node();  // shares the tree with v
  const std::string origin = o.origin();
  std::vector<std::string> keys;
  for (std::size_t b = 0;;) {
    const std::size_t e = o.key.find('.', b);
    keys.push_back(o.key.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  for (const auto& k : keys)
    if (k.empty()) throw ConfigError(origin, 0, "empty key in the dotted path '" + o.key + "'");
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin, 0, "YAML syntax error in the value: " + e.msg);
  }
  YAML::Node node = top;
  std::string path = root;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    path += "." + keys[i];
    YAML::Node child = node[keys[i]];
    if (!child.IsDefined() || child.IsNull()) {
      node[keys[i]] = YAML::Node(YAML::NodeType::Map);
      child = node[keys[i]];
    } else if (!child.IsMap()) {
      throw ConfigError(origin, 0, "'" + path + "' is not a mapping, cannot set a key below it");
    }
    node.reset(child);
  }
  if (if_absent) {
    const YAML::Node existing = node[keys.back()];
    if (existing.IsDefined() && !existing.IsNull()) return;
  }
  node[keys.back()] = value;
  v.document()->record_override(root + "." + o.key, origin);
}

}  // namespace

Value parse_document(std::string_view text, std::string_view source, std::string root,
                     const std::vector<Override>& overrides) {
  Value v = parse_document(text, source, root);
  for (const auto& o : overrides) apply_override(v, root, o, false);
  return v;
}

void fill_absent(Value& document, const std::vector<Override>& settings) {
  for (const auto& o : settings) apply_override(document, document.path(), o, true);
}

void throw_if_problems(const Value& root, std::string_view what,
                       const std::vector<std::string>& problems) {
  if (problems.empty()) return;
  std::string msg = "invalid " + std::string(what) + ", " + std::to_string(problems.size()) +
                    " problem(s):";
  for (const auto& p : problems)
    msg += "\n  " + format_location(root.source(), root.document()->line_for(root.path(), p), p);
  throw ConfigError(root.source(), 0, msg);
}

}  // namespace yaml
}  // namespace omnidwa::io
