// SPDX-License-Identifier: Apache-2.0
// semap-dds-ros-probe: subscribes to one of the ROS 2 topics semapd
// publishes for rviz2 and nav2 (or that semap-dds-pub publishes for semapd,
// rt/fix) and prints, without decoding anything, what a
// ROS 2 node would receive: first the matched writer's type name and QoS as
// discovery announced them, then each sample's serialized bytes (plain CDR,
// with its 4-byte encapsulation header) as one hex line. tests/dds/ros_cdr.py
// decodes those bytes from ROS's own .msg definitions.
//
//   semap-dds-ros-probe --topic rt/semap/markers --type MarkerArray
//       [--transient-local] [--count N] [--wait-ms T] [--duration-ms D]
//
// Prints samples until N were printed (or, with --duration-ms, for D ms
// whatever arrives), flushing each line. Exit 0 when N samples (with
// --duration-ms: at least one) were printed, 1 otherwise, 2 on bad
// arguments.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "ros2.h"

namespace {

const std::map<std::string, const dds_topic_descriptor_t*>& Types() {
  static const std::map<std::string, const dds_topic_descriptor_t*> types{
      {"MarkerArray", &visualization_msgs_msg_dds__MarkerArray__desc},
      {"OccupancyGrid", &nav_msgs_msg_dds__OccupancyGrid__desc},
      {"OccupancyGridUpdate", &map_msgs_msg_dds__OccupancyGridUpdate__desc},
      {"NavSatFix", &sensor_msgs_msg_dds__NavSatFix__desc},
  };
  return types;
}

std::string Durability(const dds_qos_t* q) {
  dds_durability_kind_t k = DDS_DURABILITY_VOLATILE;
  dds_qget_durability(q, &k);
  switch (k) {
    case DDS_DURABILITY_VOLATILE: return "volatile";
    case DDS_DURABILITY_TRANSIENT_LOCAL: return "transient_local";
    default: return "other";
  }
}

std::string Reliability(const dds_qos_t* q) {
  dds_reliability_kind_t k = DDS_RELIABILITY_BEST_EFFORT;
  dds_duration_t blocking = 0;
  dds_qget_reliability(q, &k, &blocking);
  return k == DDS_RELIABILITY_RELIABLE ? "reliable" : "best_effort";
}

std::string History(const dds_qos_t* q) {
  dds_history_kind_t k = DDS_HISTORY_KEEP_LAST;
  int32_t depth = 0;
  dds_qget_history(q, &k, &depth);
  return k == DDS_HISTORY_KEEP_ALL ? "keep_all"
                                   : "keep_last_" + std::to_string(depth);
}

// Prints the first matched writer's type and QoS; false when none matched.
bool PrintPublication(dds_entity_t reader) {
  dds_instance_handle_t ih[4];
  const dds_return_t n = dds_get_matched_publications(reader, ih, 4);
  if (n <= 0) return false;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, ih[0]);
  if (ep == nullptr) return false;
  std::printf("# topic=%s type=%s reliability=%s durability=%s history=%s\n",
              ep->topic_name, ep->type_name, Reliability(ep->qos).c_str(),
              Durability(ep->qos).c_str(), History(ep->qos).c_str());
  dds_builtintopic_free_endpoint(ep);
  return true;
}

void PrintHex(const std::vector<unsigned char>& bytes) {
  static const char* kDigits = "0123456789abcdef";
  std::string line;
  line.reserve(bytes.size() * 2);
  for (unsigned char b : bytes) {
    line.push_back(kDigits[b >> 4]);
    line.push_back(kDigits[b & 15]);
  }
  std::printf("%s\n", line.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"semap-dds-ros-probe: raw samples of a ROS 2 topic"};
  std::string topic_name;
  std::string type;
  bool transient_local = false;
  int count = 1;
  int wait_ms = 10000;
  int domain = 0;
  int duration_ms = 0;
  app.add_option("--topic", topic_name, "DDS topic (rt/...)")->required();
  app.add_option("--type", type,
                 "MarkerArray, OccupancyGrid, OccupancyGridUpdate or NavSatFix")
      ->required();
  app.add_flag("--transient-local", transient_local,
               "subscribe transient-local (a late joiner of a latched topic)");
  app.add_option("--count", count, "samples to print")->check(CLI::PositiveNumber);
  app.add_option("--wait-ms", wait_ms, "give up after this long");
  app.add_option("--domain", domain, "DDS domain id");
  app.add_option("--duration-ms", duration_ms,
                 "print whatever arrives for this long (instead of --count)");
  CLI11_PARSE(app, argc, argv);
  const auto it = Types().find(type);
  if (it == Types().end()) {
    std::fprintf(stderr, "semap-dds-ros-probe: unknown --type %s\n", type.c_str());
    return 2;
  }

  const dds_entity_t pp = dds_create_participant(domain, nullptr, nullptr);
  if (pp < 0) {
    std::fprintf(stderr, "semap-dds-ros-probe: %s\n", dds_strretcode(-pp));
    return 1;
  }
  const dds_entity_t topic =
      dds_create_topic(pp, it->second, topic_name.c_str(), nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL
                                         : DDS_DURABILITY_VOLATILE);
  const dds_entity_t reader = dds_create_reader(pp, topic, q, nullptr);
  dds_delete_qos(q);
  if (topic < 0 || reader < 0) {
    std::fprintf(stderr, "semap-dds-ros-probe: cannot subscribe %s\n",
                 topic_name.c_str());
    dds_delete(pp);
    return 1;
  }

  if (duration_ms > 0) {
    wait_ms = duration_ms;
    count = 1 << 30;
  }
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(wait_ms);
  bool announced = false;
  int printed = 0;
  while (printed < count && std::chrono::steady_clock::now() < deadline) {
    if (!announced) announced = PrintPublication(reader);
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    const dds_return_t n = dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE);
    if (n <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    if (info.valid_data) {
      std::vector<unsigned char> bytes(ddsi_serdata_size(sd));
      ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
      if (!announced) announced = PrintPublication(reader);
      PrintHex(bytes);
      std::fflush(stdout);
      ++printed;
    }
    ddsi_serdata_unref(sd);
  }
  std::fflush(stdout);
  dds_delete(pp);
  if (duration_ms > 0 ? printed == 0 : printed < count) {
    std::fprintf(stderr, "semap-dds-ros-probe: %d of %d samples of %s\n", printed,
                 count, topic_name.c_str());
    return 1;
  }
  return 0;
}
