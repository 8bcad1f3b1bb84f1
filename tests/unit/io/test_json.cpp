#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "omnidwa/io/json.hpp"
#include "omnidwa_test_support.hpp"

using omnidwa::io::Json;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

TEST(Json, NestedKeysOrderAndNaN) {
  Json j;
  j.set("outcome", "success").set("planning_time_ms.mean", 1.5).set("planning_time_ms.max", 3.0).set("n", 7);
  j.set("bad", std::nan(""));
  EXPECT_EQ(j.dump(), R"({"outcome":"success","planning_time_ms":{"mean":1.5,"max":3.0},"n":7,"bad":null})");
  EXPECT_DOUBLE_EQ(j.get_double("planning_time_ms.max"), 3.0);
  EXPECT_EQ(j.get_int("n"), 7);
  EXPECT_TRUE(std::isnan(j.get_double("bad")));
  EXPECT_THROW(j.get_double("missing"), std::runtime_error);
  EXPECT_THROW(j.get_int("outcome"), std::runtime_error);
}

TEST(Json, ParseRoundTripAndErrorsNameTheSource) {
  const Json j = Json::parse(R"({"a":[1,2,{"b":"x"}]})", "t.json");
  EXPECT_EQ(j.get("a").size(), 3u);
  EXPECT_EQ(j.get("a").at(2).get_string("b"), "x");
  try {
    Json::parse("{oops", "broken.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.json"), std::string::npos);
  }
}

TEST(Json, JsonLinesOneObjectPerLine) {
  const auto dir = omnidwa::test::temp_dir("jsonl");
  {
    omnidwa::io::JsonLinesWriter w(dir / "log.jsonl");
    for (int i = 0; i < 3; ++i) w.write(Json().set("i", i));
  }
  std::ifstream in(dir / "log.jsonl");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) EXPECT_EQ(Json::parse(line, "log").get_int("i"), n++);
  EXPECT_EQ(n, 3);
  EXPECT_THROW(omnidwa::io::JsonLinesWriter(dir / "no/such/dir/x.jsonl"), std::runtime_error);
}
}  // namespace OMNIDWA_UNITY_ID
