#include <gtest/gtest.h>

#include <cmath>

#include "dds_test_util.h"
#include "intentnav/dds/domain_options.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/ros_conversions.h"
#include "intentnav/dds/ros_names.h"
#include "ros2_msgs.h"

namespace intentnav::dds {
namespace {

TEST(DomainOptions, LoopbackXmlPinsInterfaceMulticastAndPeer) {
  std::string xml;
  ASSERT_TRUE(BuildCycloneXml(DomainOptions::Loopback(7), &xml).ok());
  EXPECT_EQ(xml,
            "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/>"
            "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
            "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32"
            "</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
            "</Domain></CycloneDDS>");
}

TEST(DomainOptions, AddressSelectsInterfaceAndTagIsEmitted) {
  DomainOptions o = DomainOptions::Loopback(3);
  o.network_interface = "127.0.0.1";
  o.discovery_tag = "run42";
  std::string xml;
  ASSERT_TRUE(BuildCycloneXml(o, &xml).ok());
  EXPECT_NE(xml.find("<NetworkInterface address=\"127.0.0.1\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Tag>run42</Tag></Discovery>"), std::string::npos) << xml;
  Participant p;
  EXPECT_TRUE(p.Open(o).ok());
  o.discovery_tag = "<x/>";
  EXPECT_EQ(ValidateDomainOptions(o).code(), StatusCode::kInvalidArgument);
}

TEST(DomainOptions, DefaultLeavesInterfaceToCyclone) {
  std::string xml;
  ASSERT_TRUE(BuildCycloneXml(DomainOptions{}, &xml).ok());
  EXPECT_EQ(xml.find("NetworkInterface"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>default</AllowMulticast>"), std::string::npos);
}

TEST(DomainOptions, RejectsBadInput) {
  DomainOptions o = DomainOptions::Loopback(0);
  o.domain_id = kMaxDomainId + 1;
  EXPECT_EQ(ValidateDomainOptions(o).code(), StatusCode::kInvalidArgument);
  o = DomainOptions::Loopback(0);
  o.network_interface = "no_such_if0";
  EXPECT_EQ(ValidateDomainOptions(o).code(), StatusCode::kInvalidArgument);
  o.network_interface = "lo\"/><x";
  EXPECT_EQ(ValidateDomainOptions(o).code(), StatusCode::kInvalidArgument);
  o.network_interface = std::string(40, 'e');
  EXPECT_EQ(ValidateDomainOptions(o).code(), StatusCode::kInvalidArgument);
  o = DomainOptions::Loopback(0);
  o.peers = {""};
  EXPECT_EQ(ValidateDomainOptions(o).code(), StatusCode::kInvalidArgument);
  o.peers = {"127.0.0.1\"/>"};
  EXPECT_EQ(ValidateDomainOptions(o).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(BuildCycloneXml(DomainOptions{}, nullptr).code(), StatusCode::kNullArgument);
}

TEST(Participant, OpensOnLoopbackAndRefusesBadOptions) {
  Participant p;
  ASSERT_TRUE(p.Open(test::TestDomain(1)).ok());
  EXPECT_TRUE(p.is_open());
  EXPECT_GT(p.handle(), 0);
  EXPECT_EQ(p.Open(test::TestDomain(1)).code(), StatusCode::kNotReady);

  // Same domain, same configuration: shares the live domain.
  Participant q;
  ASSERT_TRUE(q.Open(test::TestDomain(1)).ok());
  // Same domain, other configuration: refused rather than silently ignored.
  DomainOptions other = test::TestDomain(1);
  other.allow_multicast = true;
  Participant r;
  EXPECT_EQ(r.Open(other).code(), StatusCode::kInvalidArgument);
  // Closing one user keeps the domain alive for the other.
  p.Close();
  EXPECT_FALSE(p.is_open());
  EXPECT_GT(
      dds_create_topic(q.handle(), &std_msgs_msg_dds__Bool__desc, "rt/alive", nullptr, nullptr), 0);

  DomainOptions bad = test::TestDomain(1);
  bad.domain_id = 999;
  Participant s;
  EXPECT_EQ(s.Open(bad).code(), StatusCode::kInvalidArgument);
  bad = test::TestDomain(1);
  bad.network_interface = "nonexistent9";
  EXPECT_EQ(s.Open(bad).code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(s.is_open());
}

TEST(Participant, MalformedExtraXmlIsAnIoErrorNotAnAbort) {
  DomainOptions o = test::TestDomain(2);
  o.extra_xml = "<Bogus><Unclosed>";
  Participant p;
  const Status s = p.Open(o);
  EXPECT_EQ(s.code(), StatusCode::kIo) << s.message();
  EXPECT_FALSE(p.is_open());
  // The failed attempt left nothing behind: a good configuration opens afterwards.
  EXPECT_TRUE(p.Open(test::TestDomain(2)).ok());
}

TEST(RosNames, MapsTopicsWithRtPrefix) {
  std::string n;
  ASSERT_TRUE(RosTopicToDds("/way_point", &n).ok());
  EXPECT_EQ(n, "rt/way_point");
  ASSERT_TRUE(RosTopicToDds("/robot1/state_estimation", &n).ok());
  EXPECT_EQ(n, "rt/robot1/state_estimation");
  for (const char* bad : {"", "/", "way_point", "/a//b", "/a/", "/1a", "/a-b", "/a b"}) {
    EXPECT_EQ(RosTopicToDds(bad, &n).code(), StatusCode::kInvalidArgument) << bad;
  }
}

TEST(RosConversions, TimeAndYaw) {
  int32_t sec = 0;
  uint32_t ns = 0;
  ASSERT_TRUE(SecondsToRosTime(12.5, &sec, &ns).ok());
  EXPECT_EQ(sec, 12);
  EXPECT_EQ(ns, 500000000u);
  ASSERT_TRUE(SecondsToRosTime(3.9999999999, &sec, &ns).ok());  // rounds up into seconds
  EXPECT_EQ(sec, 4);
  EXPECT_EQ(ns, 0u);
  EXPECT_EQ(SecondsToRosTime(std::nan(""), &sec, &ns).code(), StatusCode::kNonFinite);
  EXPECT_EQ(SecondsToRosTime(-1.0, &sec, &ns).code(), StatusCode::kInvalidArgument);
  EXPECT_DOUBLE_EQ(RosTimeToSeconds(7, 250000000u), 7.25);
  for (double yaw : {0.0, 0.3, -1.2, 3.0, -3.0}) {
    EXPECT_NEAR(QuaternionToYaw(YawToQuaternion(yaw)), yaw, 1e-12);
  }
  // Scale invariant: a non-normalised quaternion gives the same heading.
  Quaternion q = YawToQuaternion(0.7);
  q.z *= 2.0;
  q.w *= 2.0;
  EXPECT_NEAR(QuaternionToYaw(q), 0.7, 1e-12);
}

}  // namespace
}  // namespace intentnav::dds
