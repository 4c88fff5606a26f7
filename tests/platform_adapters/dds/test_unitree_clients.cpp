#include <gtest/gtest.h>

#include <cmath>

#include "dds_test_util.h"
#include "intentnav/dds/g1_loco_client.h"
#include "intentnav/dds/go2_sport_client.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/request_client.h"
#include "intentnav/dds/unitree_api.h"
#include "intentnav/sim/dds_robots/simulated_unitree_robot.h"

namespace intentnav::dds {
namespace {

// Client and robot on two participants of one loopback domain.
class UnitreeTest : public ::testing::Test {
 protected:
  void OpenOn(uint32_t n, SimulatedUnitreeRobotOptions robot_options = {}) {
    ASSERT_TRUE(client_p_.Open(test::TestDomain(n)).ok());
    ASSERT_TRUE(robot_p_.Open(test::TestDomain(n)).ok());
    ASSERT_TRUE(robot_.Open(robot_p_, robot_options).ok());
  }
  // Lets the robot take what was sent (it polls with a fixed caller time).
  void DeliverTo(uint64_t requests, double now = 0.0) {
    ASSERT_TRUE(test::WaitUntil([&] {
      (void)robot_.Poll(now);
      return robot_.state().requests >= requests;
    }));
  }

  Participant client_p_, robot_p_;
  SimulatedUnitreeRobot robot_;
};

TEST_F(UnitreeTest, Go2MoveJsonAndApiIdsAreExact) {
  OpenOn(40);
  Go2SportClient go2;
  ASSERT_TRUE(go2.Open(client_p_).ok());
  ASSERT_TRUE(go2.client().WaitForMatchedReader(2.0).ok());
  EXPECT_EQ(Go2SportClient::MoveParameter(0.5, -0.25, 1.0), "{\"x\":0.5,\"y\":-0.25,\"z\":1.0}");
  ASSERT_TRUE(go2.Move(0.5, -0.25, 1.0).ok());
  DeliverTo(1);
  ASSERT_TRUE(robot_.Start().ok());  // the calls below wait for replies
  EXPECT_TRUE(go2.StopMove().ok());
  EXPECT_TRUE(go2.BalanceStand().ok());
  EXPECT_TRUE(go2.StandUp().ok());
  EXPECT_TRUE(go2.StandDown().ok());
  EXPECT_TRUE(go2.RecoveryStand().ok());
  EXPECT_TRUE(go2.Damp().ok());
  robot_.Stop();

  const auto log = robot_.requests();
  ASSERT_EQ(log.size(), 7u);
  EXPECT_EQ(log[0].api_id, 1008);
  EXPECT_EQ(log[0].parameter, "{\"x\":0.5,\"y\":-0.25,\"z\":1.0}");
  EXPECT_TRUE(log[0].noreply);
  const int64_t apis[] = {1003, 1002, 1004, 1005, 1006, 1001};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(log[i + 1].api_id, apis[i]);
    EXPECT_FALSE(log[i + 1].noreply);
    EXPECT_EQ(log[i + 1].reply_code, 0);
  }
  // identity.id increases by one per request.
  for (std::size_t i = 0; i < log.size(); ++i) EXPECT_EQ(log[i].id, static_cast<int64_t>(i + 1));
  EXPECT_EQ(robot_.state().mode, "damp");
  EXPECT_EQ(go2.Move(std::nan(""), 0, 0).code(), StatusCode::kNonFinite);
}

TEST_F(UnitreeTest, G1SetVelocityJsonIsExactOnConfigurableService) {
  SimulatedUnitreeRobotOptions ro;
  ro.flavor = UnitreeFlavor::kG1;
  ro.service = "loco";
  OpenOn(41, ro);
  G1LocoClientOptions o;
  o.request.service = "loco";
  G1LocoClient g1;
  ASSERT_TRUE(g1.Open(client_p_, o).ok());
  ASSERT_TRUE(g1.client().WaitForMatchedReader(2.0).ok());
  EXPECT_EQ(G1LocoClient::SetVelocityParameter(0.3, 0.0, -0.5, 1.0),
            "{\"velocity\":[0.3,0.0,-0.5],\"duration\":1.0}");
  ASSERT_TRUE(g1.SetVelocity(0.3, 0.0, -0.5).ok());  // default duration 1.0
  ASSERT_TRUE(g1.SetVelocity(0.1, 0.2, 0.0, 2.5).ok());
  ASSERT_TRUE(g1.StopMove().ok());
  DeliverTo(3);
  ASSERT_TRUE(robot_.Start().ok());
  EXPECT_TRUE(g1.SetFsmId(200).ok());
  robot_.Stop();
  const auto log = robot_.requests();
  ASSERT_EQ(log.size(), 4u);
  EXPECT_EQ(log[0].api_id, 7105);
  EXPECT_EQ(log[0].parameter, "{\"velocity\":[0.3,0.0,-0.5],\"duration\":1.0}");
  EXPECT_EQ(log[1].parameter, "{\"velocity\":[0.1,0.2,0.0],\"duration\":2.5}");
  EXPECT_EQ(log[2].parameter, "{\"velocity\":[0.0,0.0,0.0],\"duration\":1.0}");
  EXPECT_TRUE(log[2].noreply);
  EXPECT_EQ(log[3].api_id, 7101);
  EXPECT_EQ(log[3].parameter, "{\"data\":200}");
  EXPECT_EQ(robot_.state().fsm_id, 200);
  EXPECT_EQ(robot_.state().stop_requests, 1u);
  EXPECT_EQ(g1.SetVelocity(0, INFINITY, 0).code(), StatusCode::kNonFinite);
}

TEST_F(UnitreeTest, WrongServiceNameIsNoMatchedReader) {
  OpenOn(42);  // robot serves "sport"
  G1LocoClientOptions o;
  o.request.service = "loco";  // older-firmware name
  G1LocoClient g1;
  ASSERT_TRUE(g1.Open(client_p_, o).ok());
  const Status s = g1.SetVelocity(0.1, 0, 0);
  EXPECT_EQ(s.code(), StatusCode::kNotReady);
  EXPECT_NE(s.message().find("3102"), std::string::npos) << s.message();
}

// Fault injection: the robot's participant disappears mid-session (power loss, crash). The
// client must notice through discovery and refuse to send rather than report success.
TEST_F(UnitreeTest, RobotVanishingMidSessionTurnsRequestsInto3102) {
  OpenOn(47);
  Go2SportClient go2;
  ASSERT_TRUE(go2.Open(client_p_).ok());
  ASSERT_TRUE(go2.client().WaitForMatchedReader(2.0).ok());
  ASSERT_TRUE(go2.Move(0.2, 0.0, 0.0).ok());
  DeliverTo(1);
  robot_.Stop();
  robot_p_.Close();  // the robot's entities are deleted with its participant
  ASSERT_TRUE(test::WaitUntil([&] { return go2.client().matched_readers() == 0u; }));
  const Status s = go2.Move(0.2, 0.0, 0.0);
  EXPECT_EQ(s.code(), StatusCode::kNotReady);
  EXPECT_NE(s.message().find("3102"), std::string::npos) << s.message();
  EXPECT_EQ(go2.StopMove().code(), StatusCode::kNotReady);
}

TEST(UnitreeNoRobot, RequestsFailWith3102OrTimeout3104) {
  Participant p;
  ASSERT_TRUE(p.Open(test::TestDomain(43)).ok());
  Go2SportClient go2;
  ASSERT_TRUE(go2.Open(p).ok());
  EXPECT_EQ(go2.client().matched_readers(), 0u);
  Status s = go2.Move(0.2, 0, 0);
  EXPECT_EQ(s.code(), StatusCode::kNotReady);
  EXPECT_NE(s.message().find("unitree error 3102"), std::string::npos) << s.message();
  EXPECT_EQ(go2.StopMove().code(), StatusCode::kNotReady);
  EXPECT_EQ(go2.client().next_id(), 1);  // nothing was sent
  s = go2.client().WaitForMatchedReader(0.05);
  EXPECT_EQ(s.code(), StatusCode::kTimeout);
  EXPECT_NE(s.message().find("3102"), std::string::npos);

  // Check off (a robot that is not there yet): the write goes out, the reply times out.
  RequestClientOptions o;
  o.require_matched_reader = false;
  o.timeout_s = 0.05;
  RequestClient raw;
  ASSERT_TRUE(raw.Open(p, o).ok());
  int64_t id = 0;
  EXPECT_TRUE(raw.Send(1003, "", false, &id).ok());
  UnitreeResponse r;
  EXPECT_EQ(raw.TryTakeResponse(id, &r).code(), StatusCode::kNotReady);
  s = raw.Call(1003, "");
  EXPECT_EQ(s.code(), StatusCode::kTimeout);
  EXPECT_NE(s.message().find("unitree error 3104"), std::string::npos) << s.message();
}

TEST_F(UnitreeTest, MalformedJsonAndUnknownApiGetErrorResponses) {
  OpenOn(44);
  RequestClient client;
  ASSERT_TRUE(client.Open(client_p_).ok());
  ASSERT_TRUE(client.WaitForMatchedReader(2.0).ok());
  ASSERT_TRUE(robot_.Start().ok());
  UnitreeResponse r;
  Status s = client.Call(unitree::kGo2Move, "{\"x\":0.5,\"y\":", &r);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << s.message();
  EXPECT_EQ(r.code, unitree::kErrBadParameter);
  EXPECT_EQ(r.api_id, 1008);
  s = client.Call(unitree::kGo2Move, "{\"x\":\"fast\",\"y\":0,\"z\":0}", &r);
  EXPECT_EQ(r.code, unitree::kErrBadParameter);
  s = client.Call(9999, "", &r);
  EXPECT_EQ(s.code(), StatusCode::kIo);
  EXPECT_EQ(r.code, unitree::kErrApiNotImplemented);
  EXPECT_NE(s.message().find("3203"), std::string::npos);
  // A malformed no-reply Move is counted but not answered.
  int64_t id = 0;
  ASSERT_TRUE(client.Send(unitree::kGo2Move, "[1,2,3]", true, &id).ok());
  ASSERT_TRUE(test::WaitUntil([&] { return robot_.state().malformed_requests == 3; }));
  robot_.Stop();
  EXPECT_EQ(robot_.state().unknown_api_requests, 1u);
  EXPECT_EQ(robot_.state().replies_sent, 3u);
  EXPECT_EQ(client.TryTakeResponse(id, &r).code(), StatusCode::kNotReady);
  EXPECT_EQ(robot_.state().move_requests, 0u);  // nothing malformed moved the robot
}

TEST_F(UnitreeTest, ResponsesAreMatchedByIdentityId) {
  OpenOn(45);
  RequestClientOptions o;
  o.first_id = 1000;
  RequestClient client;
  ASSERT_TRUE(client.Open(client_p_, o).ok());
  ASSERT_TRUE(client.WaitForMatchedReader(2.0).ok());
  int64_t a = 0, b = 0;
  ASSERT_TRUE(client.Send(unitree::kGo2BalanceStand, "", false, &a).ok());
  ASSERT_TRUE(client.Send(9999, "", false, &b).ok());
  EXPECT_EQ(a, 1000);
  EXPECT_EQ(b, 1001);
  DeliverTo(2);
  UnitreeResponse r;
  // Out of order: b first, then a, each with its own status.
  EXPECT_EQ(client.WaitResponse(b, 2.0, &r).code(), StatusCode::kIo);
  EXPECT_EQ(r.id, b);
  EXPECT_TRUE(client.WaitResponse(a, 2.0, &r).ok());
  EXPECT_EQ(r.id, a);
  EXPECT_EQ(r.api_id, unitree::kGo2BalanceStand);
  EXPECT_EQ(r.code, 0);
}

TEST(UnitreeApi, TopicsServiceNamesAndCodes) {
  EXPECT_EQ(unitree::RequestTopic("sport"), "rt/api/sport/request");
  EXPECT_EQ(unitree::ResponseTopic("loco"), "rt/api/loco/response");
  EXPECT_EQ(unitree::ValidateServiceName("").code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(unitree::ValidateServiceName("a/b").code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(unitree::CodeToStatus(0, "").ok());
  EXPECT_EQ(unitree::CodeToStatus(3102, "").code(), StatusCode::kNotReady);
  EXPECT_EQ(unitree::CodeToStatus(3104, "").code(), StatusCode::kTimeout);
  EXPECT_EQ(unitree::CodeToStatus(4001, "x").code(), StatusCode::kIo);
  EXPECT_NE(unitree::CodeToStatus(4001, "x").message().find("4001"), std::string::npos);
  Participant p;
  ASSERT_TRUE(p.Open(test::TestDomain(46)).ok());
  RequestClient c;
  RequestClientOptions o;
  o.service = "bad name";
  EXPECT_EQ(c.Open(p, o).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c.Send(1, "", true).code(), StatusCode::kNotReady);
}

}  // namespace
}  // namespace intentnav::dds
