#pragma once
// The YAML side of the config descriptions (omnidwa/config/setting.hpp): ConfigReader visits a
// struct's describe() and reads each setting from one strict YAML mapping, checking its range
// where it is read, so a bad value is "FILE:LINE: planner.sampler.samples must be >= 1, got 0"
// (or "--set KEY=VALUE: ..." for a command-line override). Absent keys keep the struct's value
// (its in-class default); unknown keys are errors (finish()). Includes yaml-cpp (through
// yaml_strict.hpp): include it from .cpp files only.
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "omnidwa/config/setting.hpp"
#include "omnidwa/io/yaml_strict.hpp"

namespace omnidwa::io::yaml {

class ConfigReader {
 public:
  //! Reads from the mapping `map`; `prefix` is the dotted name of the mapping in messages
  //! ("" at a document's top, "planner" for a scenario's `planner:`).
  ConfigReader(const Value& map, std::string prefix) : map_(map.as_map()), prefix_(std::move(prefix)) {}

  //! The mapping, for keys read by hand (the description's custom() entries).
  StrictMap& map() { return map_; }
  const std::string& prefix() const { return prefix_; }
  //! Throws on every key that neither the description nor a hand reader asked for.
  void finish() const { map_.finish(); }

  void number(const char* key, double& x, config::Range r, const char*, const char*) {
    if (auto v = map_.optional(key)) {
      const double d = v->as_double();
      if (!r.contains(d)) v->fail_plain(config::range_problem(name(key), r, false, format_number(d)));
      x = d;
    }
  }
  template <class I>
  void integer(const char* key, I& x, config::Range r, const char*, const char*) {
    static_assert(std::is_integral_v<I>);
    if (auto v = map_.optional(key)) {
      std::int64_t i = 0;
      if constexpr (std::is_same_v<I, int>) i = v->as_int();
      else i = v->as_int64();
      if (!r.contains(static_cast<double>(i)) || !config::integer_fits<I>(static_cast<double>(i)))
        v->fail_plain(config::range_problem(name(key), r, true, std::to_string(i)));
      x = static_cast<I>(i);
    }
  }
  void angle_deg(const char* key, double& rad, config::Range r_deg, const char*) {
    if (auto v = map_.optional(key)) {
      const double d = v->as_double();
      if (!r_deg.contains(d)) v->fail_plain(config::range_problem(name(key), r_deg, false, format_number(d)));
      rad = d * config::kDegToRad;
    }
  }
  void flag(const char* key, bool& x, const char*) {
    if (auto v = map_.optional(key)) x = v->as_bool();
  }
  template <class E>
  void choice(const char* key, E& x, std::initializer_list<config::Choice<E>> choices, const char*) {
    if (auto v = map_.optional(key)) {
      std::vector<std::string_view> names;
      for (const auto& c : choices) names.emplace_back(c.name);
      const std::string s = v->as_one_of(names);
      for (const auto& c : choices)
        if (s == c.name) x = c.value;
    }
  }
  void vec3(const char* key, Vec3& x, config::Range r, const char*, const char*) {
    if (auto v = map_.optional(key)) {
      const Vec3 d = v->as_vec3();
      if (!r.contains(d.x()) || !r.contains(d.y()) || !r.contains(d.z()))
        v->fail_plain(name(key) + " must have every component " + r.text(false) + ", got " + format_vec(d));
      x = d;
    }
  }
  void text(const char* key, std::string& x, const char*) {
    if (auto v = map_.optional(key)) x = v->as_string();
  }
  void string_map(const char* key, std::map<std::string, std::string>& x, const char*) {
    if (auto v = map_.optional(key)) {
      StrictMap m = v->as_map();
      std::map<std::string, std::string> out;
      for (const auto& k : m.keys()) out[k] = m.required(k).as_string();
      x = std::move(out);
    }
  }
  void custom(const char*, const char*, const char*) {}  // read by hand through map()
  template <class F>
  void section(const char* key, const char*, F&& body) {
    if (auto v = map_.optional(key)) {
      ConfigReader sub(*v, name(key));
      body(sub);
      sub.finish();
    }
  }
  template <class T>
  void group(const char* key, T& s, const char* doc) {
    section(key, doc, [&](auto& sub) { describe(s, sub); });
  }

 private:
  std::string name(const char* key) const { return config::join_path(prefix_, key); }

  StrictMap map_;
  std::string prefix_;
};

//! Reads every setting of `s` that `map` holds (a whole struct from one mapping) and finishes.
template <class T>
void read_config(const Value& map, const std::string& prefix, T& s) {
  ConfigReader r(map, prefix);
  describe(s, r);
  r.finish();
}

}  // namespace omnidwa::io::yaml
