#include <gtest/gtest.h>

#include "omnidwa/io/log_schema.hpp"

using namespace omnidwa;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

TEST(LogSchema, TransitionWritesReasonByNameDetailAndNumbers) {
  Transition tr;
  tr.from = SupervisorState::FollowPath;
  tr.to = SupervisorState::Evade;
  tr.reason = TransitionReason::ThreatAtRisk;
  tr.detail = "threat id=7: ...; evading along candidate 2 of 8 (+90 deg)";
  tr.time_s = 1.5;
  tr.threat_id = 7;
  tr.candidate = 2;
  tr.candidates = 8;
  tr.candidate_angle_deg = 90.0;
  const io::Json j = io::transition_json(tr);
  EXPECT_EQ(j.get_double("t"), 1.5);
  EXPECT_EQ(j.get_string("transition.from"), "follow_path");
  EXPECT_EQ(j.get_string("transition.to"), "evade");
  EXPECT_EQ(j.get_string("transition.reason"), "threat_at_risk");
  EXPECT_EQ(j.get_string("transition.detail"), tr.detail);
  EXPECT_EQ(j.get_int("transition.threat_id"), 7);
  EXPECT_EQ(j.get_int("transition.candidate"), 2);
  EXPECT_EQ(j.get_int("transition.candidates"), 8);
  EXPECT_EQ(j.get_double("transition.candidate_angle_deg"), 90.0);
  EXPECT_EQ(io::transition_text(tr), "follow_path -> evade: " + tr.detail);

  Transition np;
  np.from = SupervisorState::Stalled;
  np.reason = TransitionReason::NewPath;
  np.detail = "new path";
  const io::Json k = io::transition_json(np);
  EXPECT_EQ(k.get_string("transition.reason"), "new_path");
  EXPECT_FALSE(k.has("transition.threat_id"));
  EXPECT_FALSE(k.has("transition.candidate"));
  EXPECT_FALSE(k.has("transition.candidates"));
}

TEST(LogSchema, CycleWritesEnumsByNameAndOptionalSimulatorFields) {
  CycleRecord c;
  c.t = 0.4;
  c.out.state = SupervisorState::Evade;
  c.out.mode = PlannerMode::Agile;
  c.out.evasion_evaluated = true;
  c.out.evasion.status = EvasionPlan::Status::Aborted;
  c.threats = 2;
  io::Json j = io::cycle_json(c);
  EXPECT_EQ(j.get_string("state"), "evade");
  EXPECT_EQ(j.get_string("mode"), "agile");
  EXPECT_EQ(j.get_string("status"), "not_planned");
  EXPECT_EQ(j.get_string("evasion.status"), "aborted");
  EXPECT_EQ(j.get_int("threats"), 2);
  EXPECT_FALSE(j.has("costs"));
  EXPECT_FALSE(j.has("cross_track_m"));
  EXPECT_FALSE(j.has("clearance_m"));
  c.cross_track_m = 0.1;
  c.clearance_m = 2.0;
  c.out.planned = true;
  c.out.plan.status = PlanStatus::Ok;
  j = io::cycle_json(c);
  EXPECT_EQ(j.get_string("status"), "ok");
  EXPECT_EQ(j.get_double("cross_track_m"), 0.1);
  EXPECT_EQ(j.get_double("clearance_m"), 2.0);
  EXPECT_TRUE(j.has("costs.goal"));
  EXPECT_TRUE(j.has("counts.feasible"));
}

TEST(LogSchema, EvasionStatusNames) {
  EXPECT_STREQ(to_string(EvasionPlan::Status::NoThreat), "no_threat");
  EXPECT_STREQ(to_string(EvasionPlan::Status::Evade), "evade");
  EXPECT_STREQ(to_string(EvasionPlan::Status::Aborted), "aborted");
  EXPECT_STREQ(to_string(EvasionPlan::Status::InvalidInput), "invalid_input");
}
}  // namespace OMNIDWA_UNITY_ID
