// Received DDS samples, through our receive paths on an in-process loopback domain:
//  - raw CDR: the payload (encapsulation header included) becomes a Cyclone serdata with
//    ddsi_serdata_from_ser_iov (Cyclone's own deserialiser / normaliser rejects malformed
//    CDR), is written with dds_writecdr and delivered locally (synchronously) to
//  - struct path: the same message types filled field by field from the fuzz bytes (NaN,
//    inf, huge values, odd strings) and written with dds_write;
// the receivers being Ros2OdometrySubscriber (finite / unit-quaternion / time-order
// validation, quaternion -> yaw), SimulatedUnitreeRobot Go2 and G1 (request JSON parsing)
// and RequestClient (response bookkeeping, code -> status). Plus the pure conversions
// (ROS time, quaternion yaw, topic and service names, Unitree error codes).
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/request_client.h"
#include "intentnav/dds/ros2_odometry_subscriber.h"
#include "intentnav/dds/ros_conversions.h"
#include "intentnav/dds/ros_names.h"
#include "intentnav/dds/unitree_api.h"
#include "intentnav/sim/dds_robots/simulated_unitree_robot.h"
#include "ros2_msgs.h"
#include "unitree_api.h"

namespace dds = intentnav::dds;
using intentnav::fuzz::FuzzInput;

namespace {

struct RawTopic {
  dds_entity_t topic = 0;
  dds_entity_t writer = 0;
  const struct ddsi_sertype* type = nullptr;
};

struct Harness {
  dds::Participant participant;
  dds::Ros2OdometrySubscriber odom;
  dds::SimulatedUnitreeRobot go2;
  dds::SimulatedUnitreeRobot g1;
  dds::RequestClient client;
  RawTopic odom_t, go2_t, g1_t, resp_t;
  double now = 0.0;
  int64_t last_id = 1;
};

Harness* g = nullptr;

void Die(const char* what) {
  std::fprintf(stderr, "fuzz_dds_decode setup: %s\n", what);
  std::abort();
}

// A writer on `name`, and the topic's sertype taken from one sample written and read back
// as serdata (the public API has no other way to reach it).
RawTopic MakeRaw(const dds_topic_descriptor_t* desc, const char* name, const void* sample) {
  RawTopic t;
  const dds_entity_t pp = g->participant.handle();
  t.topic = dds_create_topic(pp, desc, name, nullptr, nullptr);
  if (t.topic < 0) Die("topic");
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 64);
  t.writer = dds_create_writer(pp, t.topic, qos, nullptr);
  const dds_entity_t reader = dds_create_reader(pp, t.topic, qos, nullptr);
  dds_delete_qos(qos);
  if (t.writer < 0 || reader < 0) Die("writer/reader");
  if (dds_write(t.writer, sample) != 0) Die("write");
  struct ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  if (dds_takecdr(reader, &sd, 1, &info, 0) != 1 || sd == nullptr) Die("takecdr");
  t.type = sd->type;  // owned by the topic, which lives as long as the process
  ddsi_serdata_unref(sd);
  dds_delete(reader);
  return t;
}

void Setup() {
  g = new Harness;
  dds::DomainOptions o = dds::DomainOptions::Loopback(231);
  o.discovery_tag = "intentnav-fuzz-" + std::to_string(getpid());
  if (!g->participant.Open(o).ok()) Die("participant");
  dds::Ros2OdometrySubscriberOptions so;
  so.topic = "/fuzz_odom";
  so.depth = 64;
  if (!g->odom.Open(g->participant, so).ok()) Die("odometry subscriber");
  dds::SimulatedUnitreeRobotOptions ro;
  ro.request_log_capacity = 64;
  ro.service = "sport";
  if (!g->go2.Open(g->participant, ro).ok()) Die("go2");
  ro.flavor = dds::UnitreeFlavor::kG1;
  ro.service = "loco";
  if (!g->g1.Open(g->participant, ro).ok()) Die("g1");
  dds::RequestClientOptions co;
  co.service = "fuzzclient";
  co.require_matched_reader = false;
  co.max_pending_responses = 16;
  if (!g->client.Open(g->participant, co).ok()) Die("client");

  nav_msgs_msg_dds__Odometry_ odom{};
  odom.header.frame_id = const_cast<char*>("map");
  odom.child_frame_id = const_cast<char*>("sensor");
  odom.pose.pose.orientation.w = 1.0;
  g->odom_t = MakeRaw(&nav_msgs_msg_dds__Odometry__desc, "rt/fuzz_odom", &odom);
  // The stamp-0 sample above went to the subscriber too; drain it.
  (void)g->odom.Poll();
  unitree_api_msg_dds__Request_ req{};
  req.parameter = const_cast<char*>("");
  req.header.policy.noreply = true;
  g->go2_t = MakeRaw(&unitree_api_msg_dds__Request__desc, "rt/api/sport/request", &req);
  g->g1_t = MakeRaw(&unitree_api_msg_dds__Request__desc, "rt/api/loco/request", &req);
  unitree_api_msg_dds__Response_ resp{};
  resp.data = const_cast<char*>("");
  g->resp_t = MakeRaw(&unitree_api_msg_dds__Response__desc, "rt/api/fuzzclient/response", &resp);
}

void WriteRaw(const RawTopic& t, const std::vector<uint8_t>& bytes) {
  ddsrt_iovec_t iov;
  iov.iov_base = const_cast<uint8_t*>(bytes.data());
  iov.iov_len = static_cast<ddsrt_iov_len_t>(bytes.size());
  struct ddsi_serdata* sd = ddsi_serdata_from_ser_iov(t.type, SDK_DATA, 1, &iov, bytes.size());
  if (sd == nullptr) return;         // Cyclone refused the CDR
  (void)dds_writecdr(t.writer, sd);  // takes the reference
}

void FillOdometry(FuzzInput& in, nav_msgs_msg_dds__Odometry_* m, std::string* frame,
                  std::string* child) {
  m->header.stamp.sec = in.U8() < 200 ? static_cast<int32_t>(g->now) + in.U8() % 3 - 1 : in.I32();
  m->header.stamp.nanosec = in.U8() < 200 ? in.U32() % 1000000000u : in.U32();
  *frame = in.String(12);
  *child = in.String(12);
  m->header.frame_id = const_cast<char*>(frame->c_str());
  m->child_frame_id = const_cast<char*>(child->c_str());
  auto& p = m->pose.pose;
  p.position.x = in.Double(10.0);
  p.position.y = in.Double(10.0);
  p.position.z = in.Double(1.0);
  if (in.U8() < 160) {
    const double yaw = in.Double(3.0);
    p.orientation.z = std::sin(yaw / 2);
    p.orientation.w = std::cos(yaw / 2);
  } else {
    p.orientation.x = in.Double(1.0);
    p.orientation.y = in.Double(1.0);
    p.orientation.z = in.Double(1.0);
    p.orientation.w = in.Double(1.0);
  }
  auto& t = m->twist.twist;
  t.linear.x = in.Double(1.0);
  t.linear.y = in.Double(1.0);
  t.linear.z = in.Double(1.0);
  t.angular.x = in.Double(1.0);
  t.angular.y = in.Double(1.0);
  t.angular.z = in.Double(1.0);
  if (in.U8() & 1) {
    for (double& c : m->pose.covariance) c = in.Double(1.0);
  }
}

std::string JsonParameter(FuzzInput& in) {
  const uint8_t k = in.U8();
  if (k < 128) return in.String(64);  // raw text
  static const char* kKeys[] = {"x", "y", "z", "velocity", "duration", "data", "vx", ""};
  std::string s = "{";
  const int n = k % 4;
  for (int i = 0; i < n; ++i) {
    if (i > 0) s += ",";
    s += std::string("\"") + kKeys[in.U8() % 8] + "\":";
    const uint8_t v = in.U8();
    switch (v % 6) {
      case 0:
        s += std::to_string(static_cast<int16_t>(in.U16()) / 100.0);
        break;
      case 1:
        s += "1e400";
        break;
      case 2:
        s += "[" + std::to_string(in.U8() / 10.0) + "," + std::to_string(in.U8() / 10.0) + "," +
             std::to_string(in.U8() / 10.0) + "]";
        break;
      case 3:
        s += "\"str\"";
        break;
      case 4:
        s += "null";
        break;
      default:
        s += std::to_string(static_cast<int32_t>(in.U32()));
        break;
    }
  }
  return s + "}";
}

void FillRequest(FuzzInput& in, unitree_api_msg_dds__Request_* m, std::string* param,
                 std::vector<uint8_t>* binary) {
  static const int64_t kApis[] = {1001, 1002, 1003, 1004, 1005, 1006, 1008, 7101, 7105, 0, -1};
  m->header.identity.id = in.U8() < 200 ? ++g->last_id : static_cast<int64_t>(in.U64());
  m->header.identity.api_id = in.U8() < 230 ? kApis[in.U8() % 11] : static_cast<int64_t>(in.U64());
  m->header.lease.id = 0;
  m->header.policy.priority = 0;
  m->header.policy.noreply = in.Bool();
  *param = JsonParameter(in);
  m->parameter = const_cast<char*>(param->c_str());
  *binary = in.Bytes(in.U8() % 8);
  m->binary._buffer = binary->data();
  m->binary._length = static_cast<uint32_t>(binary->size());
  m->binary._maximum = m->binary._length;
  m->binary._release = false;
}

void Conversions(FuzzInput& in) {
  const double s = in.Double(1e6);
  int32_t sec = 0;
  uint32_t nsec = 0;
  if (dds::SecondsToRosTime(s, &sec, &nsec).ok()) {
    if (nsec >= 1000000000u || sec < 0) std::abort();
    if (std::fabs(dds::RosTimeToSeconds(sec, nsec) - s) > 1e-6 * (1.0 + std::fabs(s))) {
      std::abort();
    }
  }
  (void)dds::RosTimeToSeconds(in.I32(), in.U32());
  const double yaw = in.Double(3.0);
  const double back = dds::QuaternionToYaw(dds::YawToQuaternion(yaw));
  if (std::isfinite(yaw) && std::fabs(yaw) < 1e6 && !std::isfinite(back)) std::abort();
  dds::Quaternion q{in.Double(), in.Double(), in.Double(), in.Double()};
  (void)dds::QuaternionToYaw(q);
  const std::string name = in.String(24);
  std::string out;
  (void)dds::RosTopicToDds(name, &out);
  (void)dds::unitree::ValidateServiceName(name);
  (void)dds::unitree::CodeToStatus(in.I32(), name);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 8192) return 0;
  if (g == nullptr) Setup();
  FuzzInput in(data, size);
  for (int ops = 0; ops < 16 && !in.empty(); ++ops) {
    const uint8_t op = in.U8();
    g->now += 0.01;
    switch (op % 8) {
      case 0: {  // raw CDR: the length byte, then that many bytes (or the rest)
        const uint8_t which = in.U8();
        const size_t n = (op & 0x80) ? in.remaining() : static_cast<size_t>(in.U16() % 1024);
        const std::vector<uint8_t> bytes = in.Bytes(n);
        const RawTopic* topics[] = {&g->odom_t, &g->go2_t, &g->g1_t, &g->resp_t};
        WriteRaw(*topics[which % 4], bytes);
        break;
      }
      case 1:
      case 2: {
        nav_msgs_msg_dds__Odometry_ m{};
        std::string frame, child;
        FillOdometry(in, &m, &frame, &child);
        (void)dds_write(g->odom_t.writer, &m);
        break;
      }
      case 3:
      case 4: {
        unitree_api_msg_dds__Request_ m{};
        std::string param;
        std::vector<uint8_t> binary;
        FillRequest(in, &m, &param, &binary);
        (void)dds_write((op & 0x10) ? g->g1_t.writer : g->go2_t.writer, &m);
        break;
      }
      case 5: {
        unitree_api_msg_dds__Response_ m{};
        m.header.identity.id = in.U8() < 128 ? g->last_id : static_cast<int64_t>(in.U64());
        m.header.identity.api_id = static_cast<int64_t>(in.U64());
        m.header.status.code = in.U8() < 128 ? static_cast<int32_t>(3100 + in.U8()) : in.I32();
        const std::string text = in.String(32);
        m.data = const_cast<char*>(text.c_str());
        (void)dds_write(g->resp_t.writer, &m);
        break;
      }
      case 6:
        Conversions(in);
        break;
      default:
        break;
    }
    // Every receiver takes what arrived.
    (void)g->odom.Poll();
    dds::PlanarOdometry latest;
    if (g->odom.Latest(&latest).ok() && !std::isfinite(latest.yaw)) std::abort();
    (void)g->go2.Poll(g->now);
    (void)g->g1.Poll(g->now);
    dds::UnitreeResponse r;
    (void)g->client.TryTakeResponse(g->last_id, &r);
    (void)g->client.TryTakeResponse(in.U8(), &r);
  }
  if (std::getenv("INTENTNAV_FUZZ_VERBOSE") != nullptr) {
    const dds::OdometryStats& os = g->odom.stats();
    const dds::SimulatedRobotState a = g->go2.state(), b = g->g1.state();
    std::fprintf(stderr,
                 "odometry received %llu accepted %llu; go2 requests %llu moves %llu malformed "
                 "%llu; g1 requests %llu moves %llu malformed %llu\n",
                 static_cast<unsigned long long>(os.received),
                 static_cast<unsigned long long>(os.accepted),
                 static_cast<unsigned long long>(a.requests),
                 static_cast<unsigned long long>(a.move_requests),
                 static_cast<unsigned long long>(a.malformed_requests),
                 static_cast<unsigned long long>(b.requests),
                 static_cast<unsigned long long>(b.move_requests),
                 static_cast<unsigned long long>(b.malformed_requests));
  }
  return 0;
}
