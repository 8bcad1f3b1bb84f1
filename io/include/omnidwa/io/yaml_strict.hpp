#pragma once
// Strict YAML reading: the layer under every config reader (io's vehicle reader, the scenario
// reader, config_yaml.hpp's description visitor). It includes yaml-cpp: include it from .cpp
// files only, never from another public header. Every error is a ConfigError "FILE:LINE: message" that names the
// field path ("vehicle.spheres[2].radius_m") and, for a bad value, the value as written.
//
// Usage:
//   Value root = parse_document(text, "omnicopter.yaml", "vehicle");
//   StrictMap m = root.as_map();
//   model.inflation_m = m.required("inflation_m").as_double();
//   if (auto v = m.optional("name")) model.name = v->as_string();
//   m.ignore("simulation");   // known key whose contents another loader reads
//   m.finish();               // throws on every key nobody asked for
//
// Not thread-safe per document (Values of one document share its line table); separate
// documents are independent.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/io/yaml_util.hpp"

namespace omnidwa::io::yaml {

//! What all Values of one parsed document share: the source name and the line of every field
//! handed out so far (so validate() problems, which name fields, can be given lines).
class YamlDocument {
 public:
  explicit YamlDocument(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  void record(const std::string& path, int line) { lines_.emplace_back(path, line); }

  //! A value that came from the command line (`--set KEY=VALUE`) instead of the file: errors
  //! about `path` (or below it) name `origin` ("--set KEY=VALUE") instead of FILE:LINE.
  void record_override(std::string path, std::string origin) { overrides_.emplace_back(std::move(path), std::move(origin)); }
  //! The origin of the override at or above `path`, or nullptr. With `or_below`, also one
  //! below `path` (an unknown key that only an override introduced).
  const std::string* override_origin(std::string_view path, bool or_below = false) const;

  //! Line of the longest recorded field path that `text` starts with (followed by end, '.',
  //! '[', ':' or ' '), after stripping `root` + "." from the recorded paths. 0 if none.
  int line_for(std::string_view root, std::string_view text) const;

 private:
  std::string source_;
  std::vector<std::pair<std::string, int>> lines_;
  std::vector<std::pair<std::string, std::string>> overrides_;
};

class StrictMap;

//! One node of a parsed document, with its field path and location. Getters throw ConfigError
//! naming file, line, path and the value; numbers must be finite, plain (unquoted) scalars.
class Value {
 public:
  Value(YAML::Node node, std::string path, std::shared_ptr<YamlDocument> doc);

  const std::string& path() const { return path_; }
  const std::string& source() const { return doc_->source(); }
  //! 1-based line of the node, 0 if yaml-cpp has no mark for it.
  int line() const;
  const YAML::Node& node() const { return node_; }
  const std::shared_ptr<YamlDocument>& document() const { return doc_; }

  bool is_null() const { return node_.IsNull(); }
  bool is_map() const { return node_.IsMap(); }
  bool is_seq() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }

  //! Finite double; accepts plain scalars only (a quoted "1.0" is a string, an error here).
  double as_double() const;
  //! Integer in range of the type; "1.0" and "1e3" are errors.
  int as_int() const;
  std::int64_t as_int64() const;
  //! true/True/TRUE/false/False/FALSE only (not YAML 1.1's yes/no/on/off).
  bool as_bool() const;
  //! Any scalar (plain or quoted) as written; null, sequences and mappings are errors.
  std::string as_string() const;
  //! as_string() that must be one of `choices`; the error lists them.
  std::string as_one_of(std::initializer_list<std::string_view> choices) const;
  std::string as_one_of(const std::vector<std::string_view>& choices) const;

  //! [x, y, z], finite.
  Vec3 as_vec3() const;
  //! Unit quaternion, either `[w, x, y, z]` or `{rpy_deg: [roll, pitch, yaw]}` with
  //! R = Rz(yaw) Ry(pitch) Rx(roll) (angles in degrees). A [w, x, y, z] whose norm is within
  //! kQuatNormTolerance of 1 is normalised (rounded literals); anything further off is an error.
  Quat as_quat() const;
  static constexpr double kQuatNormTolerance = omnidwa::kQuatNormTolerance;

  //! A sequence of finite doubles of any length / of exactly n.
  std::vector<double> as_doubles() const;
  std::vector<double> as_doubles(std::size_t n) const;
  template <std::size_t N>
  std::array<double, N> as_array() const {
    const auto v = as_doubles(N);
    std::array<double, N> a{};
    for (std::size_t i = 0; i < N; ++i) a[i] = v[i];
    return a;
  }
  //! Six finite doubles, axis order vx, vy, vz, wx, wy, wz where it is a twist-like array.
  std::array<double, 6> as_array6() const { return as_array<6>(); }

  //! The elements of a sequence (each with path "path[i]"); an empty sequence is fine.
  std::vector<Value> as_seq() const;
  //! A mapping reader (null is an error: write `{}` for an empty mapping).
  StrictMap as_map() const;

  //! Throws ConfigError "FILE:LINE: path: message".
  [[noreturn]] void fail(std::string_view message) const;
  //! Throws ConfigError "FILE:LINE: message" (the message names the field itself).
  [[noreturn]] void fail_plain(std::string_view message) const;
  //! "'text'" for scalars, "null", "a sequence of N items", "a mapping".
  std::string describe() const;

 private:
  [[noreturn]] void fail_expected(std::string_view expected) const;
  bool is_quoted_scalar() const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<YamlDocument> doc_;
};

//! Reads named keys of one mapping and, in finish(), rejects every key that was never asked
//! for: "FILE:LINE: unknown key 'foo' in 'vehicle.spheres[2]' (allowed: center, radius_m)".
//! Construction rejects non-mappings, non-scalar keys and duplicate keys.
class StrictMap {
 public:
  explicit StrictMap(const Value& map);

  const std::string& path() const { return map_.path(); }
  const Value& value() const { return map_; }

  //! The value of `key`; throws "missing required key" naming the mapping if it is absent.
  Value required(std::string_view key);
  //! The value of `key`, or nullopt if absent. The key becomes known either way.
  std::optional<Value> optional(std::string_view key);
  //! Whether `key` is present; the key becomes known.
  bool has(std::string_view key);
  //! Marks `key` known without reading it (a section another loader reads).
  void ignore(std::string_view key);
  //! Throws one ConfigError listing every present key that was never asked for.
  void finish() const;
  //! The keys present, in file order.
  std::vector<std::string> keys() const;

 private:
  struct Entry {
    std::string key;
    int line;  // 1-based line of the key
    YAML::Node value;
  };
  const Entry* find(std::string_view key) const;
  void know(std::string_view key);

  Value map_;
  std::vector<Entry> entries_;
  std::vector<std::string> known_;
};

//! Parses `text` as exactly one YAML document whose top level is a mapping. The returned
//! Value has path `root` (e.g. "vehicle"). Syntax errors become "FILE:LINE: YAML syntax error
//! at column C: ...".
Value parse_document(std::string_view text, std::string_view source, std::string root);

//! One `--set KEY=VALUE`: KEY a dotted path of mapping keys below the root ("planner.sampler.samples"),
//! VALUE a YAML scalar or flow collection ("0", "[1, 2, 3]", "{a: 1}").
struct Override {
  std::string key;
  std::string value;
  //! Splits "KEY=VALUE" at the first '='; throws ConfigError naming the text when there is
  //! none or KEY is empty.
  static Override parse(std::string_view key_equals_value);
  //! Where it came from, for errors: "--set KEY=VALUE", or "SOURCE: KEY=VALUE" when `source`
  //! is set (e.g. "profile faithful").
  std::string origin() const { return (source.empty() ? "--set " : source + ": ") + key + "=" + value; }
  std::string source;
};

//! parse_document, then each override replaces (or adds) its key in the tree, creating the
//! mappings on its path; later overrides win. Errors about an overridden value name the
//! override ("--set KEY=VALUE: ...") instead of FILE:LINE.
Value parse_document(std::string_view text, std::string_view source, std::string root,
                     const std::vector<Override>& overrides);

//! Each setting whose key the document (after its overrides) does not hold yet is added, as
//! parse_document's overrides are: a profile's settings, below the file and --set. Errors about
//! them name the setting's origin().
void fill_absent(Value& document, const std::vector<Override>& settings);

//! Throws ConfigError "FILE: invalid WHAT, N problem(s):" followed by one "FILE:LINE: problem"
//! line per problem (LINE from the field each problem names, when it was read from `root`'s
//! document). Does nothing when `problems` is empty.
void throw_if_problems(const Value& root, std::string_view what,
                       const std::vector<std::string>& problems);

}  // namespace omnidwa::io::yaml
