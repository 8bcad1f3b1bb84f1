// The YAML side of the config descriptions: ConfigReader (strict keys, range checks where the
// value is read, FILE:LINE), --set overrides (yaml::Override) and the reference table.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "omnidwa/config/schema.hpp"
#include "omnidwa/io/config_yaml.hpp"

namespace omnidwa::io {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

using ::testing::HasSubstr;

enum class Colour { Red, Green };

struct Inner {
  double gain = 2.0;
};
template <class V>
void describe(Inner& c, V& v) {
  v.number("gain", c.gain, config::Range::positive(), "", "a gain");
}

struct Demo {
  double period_s = 0.2;
  int count = 5;
  std::size_t capacity = 10;
  bool on = true;
  Colour colour = Colour::Red;
  double angle_rad = 0.5;
  Vec3 offset = Vec3::Zero();
  std::string label = "x";
  std::map<std::string, std::string> tags;
  Inner inner;
};
template <class V>
void describe(Demo& c, V& v) {
  using config::Range;
  v.number("period_s", c.period_s, Range::positive(), "s", "the period");
  v.integer("count", c.count, Range::in(1, 100), "", "how many");
  v.integer("capacity", c.capacity, Range::at_least(1), "", "room");
  v.flag("on", c.on, "switch");
  v.choice("colour", c.colour, {{"red", Colour::Red}, {"green", Colour::Green}}, "colour");
  v.angle_deg("angle_deg", c.angle_rad, Range::non_negative(), "an angle");
  v.vec3("offset", c.offset, config::Range::any(), "m", "offset");
  v.text("label", c.label, "label");
  v.string_map("tags", c.tags, "tags");
  v.group("inner", c.inner, "the inner block");
}

Demo read(const std::string& text, const std::vector<std::string>& sets = {}) {
  std::vector<yaml::Override> o;
  for (const auto& s : sets) o.push_back(yaml::Override::parse(s));
  const yaml::Value root = yaml::parse_document(text, "demo.yaml", "demo", o);
  Demo d;
  yaml::read_config(root, "", d);
  return d;
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    read(text, sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << text;
  return {};
}

TEST(ConfigYaml, AbsentKeysKeepTheDefaults) {
  const Demo d = read("label: y\n");
  EXPECT_EQ(d.period_s, 0.2);
  EXPECT_EQ(d.count, 5);
  EXPECT_EQ(d.colour, Colour::Red);
  EXPECT_EQ(d.inner.gain, 2.0);
  EXPECT_EQ(d.label, "y");
}

TEST(ConfigYaml, EveryKindIsRead) {
  const Demo d = read(
      "period_s: 0.5\ncount: 7\ncapacity: 3\non: false\ncolour: green\nangle_deg: 90\noffset: [1, 2, 3]\n"
      "label: z\ntags: {a: b, c: '1'}\ninner: {gain: 4}\n");
  EXPECT_EQ(d.period_s, 0.5);
  EXPECT_EQ(d.count, 7);
  EXPECT_EQ(d.capacity, 3u);
  EXPECT_FALSE(d.on);
  EXPECT_EQ(d.colour, Colour::Green);
  EXPECT_EQ(d.angle_rad, 90.0 * (kPi / 180.0));
  EXPECT_EQ(d.offset, Vec3(1, 2, 3));
  EXPECT_EQ(d.tags, (std::map<std::string, std::string>{{"a", "b"}, {"c", "1"}}));
  EXPECT_EQ(d.inner.gain, 4.0);
}

TEST(ConfigYaml, OutOfRangeNamesFileLineKeyValueAndRange) {
  EXPECT_THAT(error_of("label: y\nperiod_s: -1\n"), HasSubstr("demo.yaml:2: period_s must be finite and > 0, got -1"));
  EXPECT_THAT(error_of("count: 0\n"), HasSubstr("demo.yaml:1: count must be in [1, 100], got 0"));
  EXPECT_THAT(error_of("capacity: 0\n"), HasSubstr("capacity must be >= 1, got 0"));
  EXPECT_THAT(error_of("inner:\n  gain: 0\n"), HasSubstr("demo.yaml:2: inner.gain must be finite and > 0, got 0"));
  EXPECT_THAT(error_of("angle_deg: -5\n"), HasSubstr("angle_deg must be finite and >= 0, got -5"));
  EXPECT_THAT(error_of("colour: blue\n"), HasSubstr("expected one of {red, green}, got 'blue'"));
  EXPECT_THAT(error_of("count: 1.5\n"), HasSubstr("demo.count: expected an integer, got '1.5'"));
}

TEST(ConfigYaml, UnknownKeysAreErrorsWithAHint) {
  EXPECT_THAT(error_of("period: 1\n"), HasSubstr("demo.yaml:1: unknown key 'period' in 'demo' (did you mean 'period_s'?"));
  EXPECT_THAT(error_of("inner: {gian: 1}\n"), HasSubstr("unknown key 'gian' in 'demo.inner'"));
}

TEST(ConfigYaml, SetOverridesReplaceOrAddKeys) {
  const Demo d = read("count: 7\ninner: {gain: 4}\n", {"count=9", "inner.gain=3", "offset=[0, 0, 1]", "tags.k=v", "label=q"});
  EXPECT_EQ(d.count, 9);
  EXPECT_EQ(d.inner.gain, 3.0);
  EXPECT_EQ(d.offset, Vec3(0, 0, 1));
  EXPECT_EQ(d.tags.at("k"), "v");
  EXPECT_EQ(d.label, "q");
  EXPECT_EQ(read("label: y\n", {"count=2", "count=3"}).count, 3);  // the last one wins
}

TEST(ConfigYaml, SetErrorsNameTheOverride) {
  EXPECT_THAT(error_of("label: y\n", {"count=0"}), HasSubstr("--set count=0: count must be in [1, 100], got 0"));
  EXPECT_THAT(error_of("label: y\n", {"inner.gian=1"}), HasSubstr("--set inner.gian=1: unknown key 'gian' in 'demo.inner'"));
  EXPECT_THAT(error_of("label: y\n", {"inr.gain=1"}), HasSubstr("--set inr.gain=1: unknown key 'inr' in 'demo'"));
  EXPECT_THAT(error_of("label: y\n", {"period_s=abc"}), HasSubstr("--set period_s=abc: demo.period_s: expected a finite number"));
  EXPECT_THAT(error_of("label: y\n", {"label.x=1"}), HasSubstr("--set label.x=1: 'demo.label' is not a mapping"));
  EXPECT_THROW(yaml::Override::parse("count"), ConfigError);
  EXPECT_THROW(yaml::Override::parse("=1"), ConfigError);
  // A file error elsewhere still names the file and line.
  EXPECT_THAT(error_of("label: y\ncount: 0\n", {"period_s=1"}), HasSubstr("demo.yaml:2: count must be"));
}

TEST(ConfigYaml, RangeCheckIsTheValidatorOfTheSameDescription) {
  Demo d;
  EXPECT_TRUE(config::range_problems(d, "demo").empty());
  d.period_s = 0.0;
  d.count = 101;
  d.inner.gain = -1.0;  // a group: its own validate() checks it, not the parent's
  const auto p = config::range_problems(d, "demo");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], "demo.period_s must be finite and > 0, got 0");
  EXPECT_EQ(p[1], "demo.count must be in [1, 100], got 101");
}

TEST(ConfigYaml, SchemaRowsComeFromTheDefaults) {
  const auto rows = config::schema_of<Demo>();
  ASSERT_EQ(rows.size(), 11u);  // 9 settings, the inner mapping and inner.gain
  EXPECT_EQ(rows[0].key, "period_s");
  EXPECT_EQ(rows[0].default_value, "0.2");
  EXPECT_EQ(rows[0].unit, "s");
  EXPECT_EQ(rows[0].allowed, "finite and > 0");
  EXPECT_EQ(rows.back().key, "inner.gain");
  EXPECT_THAT(config::schema_markdown(rows), HasSubstr("| `count` | integer | `5` |  | in [1, 100] | how many |"));
}

}  // namespace
}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa::io
