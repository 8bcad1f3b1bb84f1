#pragma once
// The reference table of a description (config/setting.hpp): one row per setting with its key
// path, type, default (from a default-constructed struct), unit, allowed values and doc. Feeds
// `omnidwa config --schema` and the generated table in docs/scenarios.md.
#include <map>
#include <string>
#include <vector>

#include "omnidwa/config/setting.hpp"

namespace omnidwa::config {

struct SettingRow {
  std::string key;      //!< dotted YAML path ("planner.sampler.samples")
  std::string type;     //!< number, integer, bool, one of {...}, [x, y, z], string, mapping, ...
  std::string default_value;
  std::string unit;
  std::string allowed;  //!< the range ("finite and > 0"), empty when anything of the type goes
  std::string doc;
};

//! Collects SettingRows while visiting a description.
class SchemaCollector {
 public:
  explicit SchemaCollector(std::vector<SettingRow>& out, std::string prefix = "") : out_(&out), prefix_(std::move(prefix)) {}

  void number(const char* key, const double& x, Range r, const char* unit, const char* doc) {
    add(key, "number", format_number(x), unit, r.text(false), doc);
  }
  template <class I>
  void integer(const char* key, const I& x, Range r, const char* unit, const char* doc) {
    add(key, "integer", std::to_string(x), unit, r.text(true), doc);
  }
  void angle_deg(const char* key, const double& rad, Range r_deg, const char* doc) {
    add(key, "number", format_number(std::round(rad / kDegToRad * 1e9) / 1e9), "deg", r_deg.text(false), doc);
  }
  void flag(const char* key, const bool& x, const char* doc) { add(key, "bool", x ? "true" : "false", "", "", doc); }
  template <class E>
  void choice(const char* key, const E& x, std::initializer_list<Choice<E>> choices, const char* doc) {
    std::string names, def;
    for (const auto& c : choices) {
      names += (names.empty() ? "" : ", ") + std::string(c.name);
      if (c.value == x) def = c.name;
    }
    add(key, "choice", def, "", "one of {" + names + "}", doc);
  }
  void vec3(const char* key, const Vec3& x, Range r, const char* unit, const char* doc) {
    add(key, "[x, y, z]", "[" + format_number(x.x()) + ", " + format_number(x.y()) + ", " + format_number(x.z()) + "]", unit,
        "each " + r.text(false), doc);
  }
  void text(const char* key, const std::string& x, const char* doc) { add(key, "string", x.empty() ? "\"\"" : x, "", "", doc); }
  void string_map(const char* key, const std::map<std::string, std::string>&, const char* doc) {
    add(key, "mapping string -> string", "{}", "", "", doc);
  }
  void custom(const char* key, const char* type, const char* doc) { add(key, type, "", "", "", doc); }
  template <class F>
  void section(const char* key, const char* doc, F&& body) {
    add(key, "mapping", "", "", "", doc);
    SchemaCollector sub(*out_, join_path(prefix_, key));
    body(sub);
  }
  template <class T>
  void group(const char* key, const T& s, const char* doc) {
    section(key, doc, [&](auto& sub) { describe(const_cast<T&>(s), sub); });
  }

 private:
  void add(const char* key, std::string type, std::string def, const char* unit, std::string allowed, const char* doc) {
    out_->push_back({join_path(prefix_, key), std::move(type), std::move(def), unit, std::move(allowed), doc});
  }
  std::vector<SettingRow>* out_;
  std::string prefix_;
};

//! The rows of T's description, defaults from T{}.
template <class T>
std::vector<SettingRow> schema_of() {
  std::vector<SettingRow> rows;
  T defaults{};
  SchemaCollector c(rows);
  describe(defaults, c);
  return rows;
}

//! A Markdown table: | key | type | default | unit | allowed | meaning |.
std::string schema_markdown(const std::vector<SettingRow>& rows);

}  // namespace omnidwa::config
