// The other side of the DDS C API tests, in its own process (its own Cyclone domain
// instance, so everything crosses the loopback interface): raw DDS readers of the ROS 2
// topics that print what arrives on the wire, and the simulated Unitree robot that prints
// every request it took. Its domain settings are written here: interface lo, no multicast,
// peer 127.0.0.1, participant index auto, the test's discovery tag.
//
//   capi_dds_peer listen DOMAIN TAG SECONDS COUNT
//     prints "ready", then "<dds topic> <hex of the serialized sample>" for each sample on
//     rt/way_point (PointStamped) and rt/vlm_target_reached (PointStamped), until COUNT
//     samples or SECONDS passed (exit 1 then)
//   capi_dds_peer unitree DOMAIN TAG go2|g1 SECONDS
//     runs the simulated robot on service "sport" for SECONDS, stamping requests with the
//     monotonic clock (CLOCK_MONOTONIC seconds, the tests' `now`), prints "ready" at the
//     start and "request <api id> <received time> <parameter>" for each request at the end
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "dds_test_util.h"
#include "intentnav/dds/participant.h"
#include "intentnav/sim/dds_robots/simulated_unitree_robot.h"
#include "ros2_msgs.h"

namespace {

using intentnav::dds::DomainOptions;

DomainOptions Domain(const char* id, const char* tag) {
  DomainOptions o = DomainOptions::Loopback(static_cast<uint32_t>(std::atoi(id)));
  o.discovery_tag = tag;
  return o;
}

std::string Hex(const std::vector<uint8_t>& b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (uint8_t v : b) {
    s += d[v >> 4];
    s += d[v & 15];
  }
  return s;
}

dds_entity_t Reader(dds_entity_t participant, const char* topic_name) {
  const dds_entity_t topic = dds_create_topic(
      participant, &geometry_msgs_msg_dds__PointStamped__desc, topic_name, nullptr, nullptr);
  if (topic < 0) return topic;
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 32);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  return reader;
}

int Listen(char** argv) {
  intentnav::dds::Participant p;
  if (!p.Open(Domain(argv[2], argv[3])).ok()) return 1;
  const double seconds = std::atof(argv[4]);
  const int count = std::atoi(argv[5]);
  const dds_entity_t readers[2] = {Reader(p.handle(), "rt/way_point"),
                                   Reader(p.handle(), "rt/vlm_target_reached")};
  const char* names[2] = {"rt/way_point", "rt/vlm_target_reached"};
  if (readers[0] < 0 || readers[1] < 0) return 1;
  std::printf("ready\n");
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  int got = 0;
  while (got < count) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) {
      std::fprintf(stderr, "capi_dds_peer: %d of %d samples within %.1f s\n", got, count, seconds);
      return 1;
    }
    for (int i = 0; i < 2; ++i) {
      std::vector<uint8_t> bytes;
      while (intentnav::dds::test::TakeRawSample(readers[i], &bytes)) {
        std::printf("%s %s\n", names[i], Hex(bytes).c_str());
        std::fflush(stdout);
        ++got;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return 0;
}

int Unitree(char** argv) {
  intentnav::dds::Participant p;
  if (!p.Open(Domain(argv[2], argv[3])).ok()) return 1;
  intentnav::dds::SimulatedUnitreeRobotOptions o;
  o.flavor = std::strcmp(argv[4], "g1") == 0 ? intentnav::dds::UnitreeFlavor::kG1
                                             : intentnav::dds::UnitreeFlavor::kGo2;
  intentnav::dds::SimulatedUnitreeRobot robot;
  if (!robot.Open(p, o).ok()) return 1;
  // The epoch of the steady clock: received times are CLOCK_MONOTONIC seconds.
  if (!robot.Start(0.001, std::chrono::steady_clock::time_point{}).ok()) return 1;
  std::printf("ready\n");
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(argv[5])));
  robot.Stop();
  for (const intentnav::dds::SimulatedRequest& r : robot.requests()) {
    std::printf("request %lld %.6f %s\n", static_cast<long long>(r.api_id), r.received_time,
                r.parameter.empty() ? "-" : r.parameter.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int rc = 2;
  if (argc == 6 && std::strcmp(argv[1], "listen") == 0) rc = Listen(argv);
  if (argc == 6 && std::strcmp(argv[1], "unitree") == 0) rc = Unitree(argv);
  if (rc == 2) std::fprintf(stderr, "usage: %s listen|unitree DOMAIN TAG ...\n", argv[0]);
  dds_delete(DDS_CYCLONEDDS_HANDLE);  // the domain too: nothing left for LSan
  return rc;
}
