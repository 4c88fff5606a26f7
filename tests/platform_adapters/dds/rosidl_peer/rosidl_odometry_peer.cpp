// A raw Cyclone DDS application on nav_msgs/Odometry compiled by idlc, with XTypes type
// information, from rosidl-style IDL (nav_msgs_odometry.idl) or from IDL with inline arrays
// (nav_msgs_odometry_inline.idl): an independent peer of the SDK's odometry reader and
// writer. Its domain XML is written here by hand.
//
//   rosidl_odometry_peer publish DOMAIN TAG reliable|best_effort SECONDS
//     publishes x = 1.5, y = -2.25, yaw = 0.5 (stamp 7.5 s) at 50 Hz for SECONDS
//   rosidl_odometry_peer subscribe DOMAIN TAG SECONDS
//     exit 0 once it takes a sample with x = 3.0, y = 4.0 (what the test publishes)
#include <dds/dds.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include PEER_TYPES_HEADER  // nav_msgs_odometry.h (rosidl-style) or ..._inline.h

namespace {

dds_entity_t OpenParticipant(uint32_t domain, const std::string& tag) {
  const std::string xml =
      "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/>"
      "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
      "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32"
      "</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers><Tag>" +
      tag + "</Tag></Discovery></Domain></CycloneDDS>";
  const dds_entity_t d = dds_create_domain(domain, xml.c_str());
  if (d < 0) return d;
  return dds_create_participant(domain, nullptr, nullptr);
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s publish|subscribe DOMAIN TAG ...\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  const dds_entity_t p = OpenParticipant(static_cast<uint32_t>(std::atoi(argv[2])), argv[3]);
  if (p < 0) {
    std::fprintf(stderr, "participant: %s\n", dds_strretcode(p));
    return 1;
  }
  const dds_entity_t topic = dds_create_topic(p, &nav_msgs_msg_dds__Odometry__desc,
                                              "rt/state_estimation", nullptr, nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  if (mode == "publish" && argc == 6) {
    const bool reliable = std::strcmp(argv[4], "reliable") == 0;
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, reliable ? 10 : 5);
    const dds_entity_t w = dds_create_writer(p, topic, qos, nullptr);
    dds_delete_qos(qos);
    nav_msgs_msg_dds__Odometry_ m;
    std::memset(&m, 0, sizeof m);
    m.header.stamp.sec = 7;
    m.header.stamp.nanosec = 500000000u;
    m.header.frame_id = const_cast<char*>("map");
    m.child_frame_id = const_cast<char*>("sensor");
    m.pose.pose.position.x = 1.5;
    m.pose.pose.position.y = -2.25;
    m.pose.pose.orientation.z = std::sin(0.25);
    m.pose.pose.orientation.w = std::cos(0.25);
    for (int i = 0; i < 36; ++i) m.pose.covariance[i] = i;
    m.twist.twist.linear.x = 0.4;
    const double seconds = std::atof(argv[5]);
    while (Seconds(t0) < seconds) {
      if (dds_write(w, &m) < 0) return 1;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    dds_delete(DDS_CYCLONEDDS_HANDLE);  // the domain too: nothing left for LSan
    return 0;
  }
  if (mode == "subscribe") {
    const dds_entity_t r = dds_create_reader(p, topic, nullptr, nullptr);  // reliable default
    const double seconds = std::atof(argv[4]);
    while (Seconds(t0) < seconds) {
      void* samples[1] = {nullptr};
      dds_sample_info_t info;
      if (dds_take(r, samples, &info, 1, 1) == 1) {
        const auto* m = static_cast<const nav_msgs_msg_dds__Odometry_*>(samples[0]);
        const bool ok =
            info.valid_data && m->pose.pose.position.x == 3.0 && m->pose.pose.position.y == 4.0;
        (void)dds_return_loan(r, samples, 1);
        if (ok) {
          dds_delete(DDS_CYCLONEDDS_HANDLE);  // the domain too: nothing left for LSan
          return 0;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::fprintf(stderr, "no odometry from the SDK within %.1f s\n", seconds);
    dds_delete(DDS_CYCLONEDDS_HANDLE);  // the domain too: nothing left for LSan
    return 1;
  }
  return 2;
}
