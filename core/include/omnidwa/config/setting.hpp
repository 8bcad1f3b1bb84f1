#pragma once
// One description per setting. Every config struct has a free function
//
//   template <class V> void describe(Struct& s, V& v);
//
// (found by argument-dependent lookup) that names each of its settings once, with its YAML
// key, the struct member, the allowed range, the unit and a one-line doc:
//
//   v.number("period_s", c.period_s, Range::positive(), "s", "planning period = dt");
//   v.integer("samples", c.samples, Range::at_least(1), "", "N, the sampled commands");
//   v.flag("best_first", c.best_first, "evaluate in ascending lower bound");
//   v.choice("kind", c.kind, {{"adaptive", SamplerKind::Adaptive}, {"uniform", ...}}, "...");
//   v.angle_deg("goal_tolerance_deg", c.goal_tolerance_rad, Range::positive(), "...");
//   v.group("sampler", c.sampler, "the sampler");            // a member struct (its describe())
//   v.section("collision", "doc", [&](auto& sub) { sub.flag(...); });  // a block of this struct
//
// The in-class default of the member is the default (read from a default-constructed struct).
// The visitors that walk a description: RangeCheck (below; the range part of validate()), the
// YAML reader (io/config_yaml.hpp; strict, errors FILE:LINE), the reference table
// (io/config_schema.hpp: `omnidwa config --schema`) and `--set KEY=VALUE`.
// Visitor methods: number, integer (a value outside the member's integer type is out of
// range too), vec3 (the range applies to each component), flag, choice, angle_deg, vec3, text, string_map, section,
// group (a member struct with its own describe() and validate()), custom (a key read by hand,
// e.g. a scenario's `path:`; only the reference table lists it).
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/validation.hpp"

namespace omnidwa::config {

//! Allowed values of a number: finite, within [lo, hi] (open ends where *_open). The default
//! (-inf, inf) = any finite number.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool checked = true;  //!< false: no check at all (Range::none(), e.g. a setting unused in this mode)

  static constexpr Range any() { return {}; }
  static constexpr Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static constexpr Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static constexpr Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static constexpr Range in(double lo, double hi) { return {lo, hi, false, false}; }
  //! (0, hi]: a positive quantity with an upper limit (ranges exclude values that would
  //! overflow a count, a time step or an index later; docs/reliability.md).
  static constexpr Range positive_at_most(double hi) { return {0.0, hi, true, false}; }
  static constexpr Range none() { return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), false, false, false}; }

  bool has_lo() const { return std::isfinite(lo); }
  bool has_hi() const { return std::isfinite(hi); }
  //! Finite and within the range.
  bool contains(double v) const {
    if (!checked) return true;
    if (!std::isfinite(v)) return false;
    if (has_lo() && (lo_open ? !(v > lo) : !(v >= lo))) return false;
    if (has_hi() && (hi_open ? !(v < hi) : !(v <= hi))) return false;
    return true;
  }
  //! What a value must be: "finite and > 0", "in [0, 1]", ">= 1" (integers), "finite".
  std::string text(bool integer) const {
    if (!checked) return "";
    // Integers' bounds in full ("1000000", not "1e+06").
    const auto num = [integer](double v) {
      return integer && v == std::floor(v) && std::abs(v) < 9e15 ? std::to_string(static_cast<long long>(v)) : format_number(v);
    };
    if (has_lo() && has_hi())
      return std::string("in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
    std::string s = integer ? "" : "finite";
    auto add = [&](const std::string& t) { s += (s.empty() ? "" : " and ") + t; };
    if (has_lo()) add((lo_open ? "> " : ">= ") + num(lo));
    if (has_hi()) add((hi_open ? "< " : "<= ") + num(hi));
    return s.empty() ? "any integer" : s;
  }
};

//! True when v is a value of the integer type I (a negative number never fits an unsigned
//! type: -5 would wrap to 18446744073709551611).
template <class I>
bool integer_fits(double v) {
  return v >= static_cast<double>(std::numeric_limits<I>::min()) && v <= static_cast<double>(std::numeric_limits<I>::max());
}

//! One allowed word of a choice and the value it stands for.
template <class E>
struct Choice {
  const char* name;
  E value;
};

//! Degrees <-> radians for the settings written in degrees (angle_deg).
inline constexpr double kDegToRad = kPi / 180.0;

//! "PATH must be RANGE, got VALUE": the one form of a range problem (validate() and the readers).
inline std::string range_problem(const std::string& path, const Range& r, bool integer, const std::string& value) {
  return path + " must be " + r.text(integer) + ", got " + value;
}

inline std::string join_path(const std::string& prefix, const char* key) {
  return prefix.empty() ? std::string(key) : prefix + "." + key;
}

//! The range part of validate(): walks a description and appends one problem per setting out
//! of its range, naming "prefix.key" and the value. Allocates; never throws.
class RangeCheck {
 public:
  RangeCheck(std::string prefix, std::vector<std::string>& out) : prefix_(std::move(prefix)), out_(&out) {}

  void number(const char* key, const double& x, Range r, const char*, const char*) {
    if (!r.contains(x)) out_->push_back(range_problem(join_path(prefix_, key), r, false, format_number(x)));
  }
  template <class I>
  void integer(const char* key, const I& x, Range r, const char*, const char*) {
    static_assert(std::is_integral_v<I>);
    if (!r.contains(static_cast<double>(x)) || !integer_fits<I>(static_cast<double>(x))) out_->push_back(range_problem(join_path(prefix_, key), r, true, std::to_string(x)));
  }
  //! `rad` holds the value in radians; the key, the range and the message are in degrees.
  void angle_deg(const char* key, const double& rad, Range r_deg, const char*) {
    const double deg = rad / kDegToRad;
    if (!r_deg.contains(deg)) out_->push_back(range_problem(join_path(prefix_, key), r_deg, false, format_number(deg)));
  }
  void flag(const char*, const bool&, const char*) {}
  template <class E>
  void choice(const char*, const E&, std::initializer_list<Choice<E>>, const char*) {}
  //! Each component must be within r.
  void vec3(const char* key, const Vec3& x, Range r, const char*, const char*) {
    if (!r.contains(x.x()) || !r.contains(x.y()) || !r.contains(x.z()))
      out_->push_back(join_path(prefix_, key) + " must have every component " + r.text(false) + ", got " + format_vec(x));
  }
  void text(const char*, const std::string&, const char*) {}
  void string_map(const char*, const std::map<std::string, std::string>&, const char*) {}
  void custom(const char*, const char*, const char*) {}
  //! A block of settings of this struct: checked here.
  template <class F>
  void section(const char* key, const char*, F&& body) {
    RangeCheck sub(join_path(prefix_, key), *out_);
    body(sub);
  }
  //! A member struct with a validate() of its own: the parent's validate() calls that one, so
  //! the parent's range check does not descend.
  template <class T>
  void group(const char*, const T&, const char*) {}

 private:
  std::string prefix_;
  std::vector<std::string>* out_;
};

//! Every range problem of `c` (a struct with a describe()), its fields named "prefix.key".
template <class T>
std::vector<std::string> range_problems(const T& c, const std::string& prefix) {
  std::vector<std::string> out;
  RangeCheck v(prefix, out);
  describe(const_cast<T&>(c), v);  // RangeCheck only reads
  return out;
}

}  // namespace omnidwa::config

namespace omnidwa::config {

//! Appends `problems` to `out` with a leading `from` (a struct's own name for itself, e.g.
//! "sampler") replaced by `to` (where it sits, e.g. "planner.sampler"); others get `to` + ": ".
inline void append_rebased(std::vector<std::string>& out, std::vector<std::string> problems, const std::string& from,
                           const std::string& to) {
  for (auto& e : problems) {
    if (e.compare(0, from.size(), from) == 0) out.push_back(to + e.substr(from.size()));
    else out.push_back(to + ": " + e);
  }
}

}  // namespace omnidwa::config
