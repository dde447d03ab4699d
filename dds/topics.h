// SPDX-License-Identifier: Apache-2.0
// The DDS topic names semapd and its clients use (DESIGN section 5). All of
// semap's own topics share a prefix so that tests can isolate themselves
// (unique topic names, as Cyclone's create_unique_topic_name); the ROS 2
// topics are fixed by rmw_cyclonedds ("rt/" + ROS name). An Endpoint also
// says which DDS Security identity a participant takes, if any.
#pragma once

#include <cstdint>
#include <string>

namespace semap::dds {

/** Default prefix of semap's own topics. */
inline constexpr const char* kDefaultTopicPrefix = "semap/";

/** Where to meet: domain id and topic prefix, and who we are when the
 * domain is secured (dds/security.h). Copyable value type. */
struct Endpoint {
  uint32_t domain = 0;
  std::string topic_prefix = kDefaultTopicPrefix;
  /** DDS Security directory (certificates, governance, permissions);
   * empty: a participant without security, as before. */
  std::string security_dir;
  /** The identity in security_dir: NAME_cert.pem, NAME_key.pem,
   * NAME_permissions.p7s. */
  std::string identity;

  std::string pose_topic() const { return topic_prefix + "pose"; }        // PoseUpdate
  std::string joints_topic() const { return topic_prefix + "joints"; }    // JointUpdate
  std::string gnss_topic() const { return topic_prefix + "gnss"; }        // GnssFix
  std::string batch_topic() const { return topic_prefix + "batch"; }      // Batch
  std::string command_topic() const { return topic_prefix + "command"; }  // ObjectCommand
  std::string changes_topic() const { return topic_prefix + "changes"; }  // RelationChange
  std::string facts_topic() const { return topic_prefix + "facts"; }      // RelationFact
  std::string status_topic() const { return topic_prefix + "status"; }    // Status
  /** Plain echo (PoseUpdate in, PoseUpdate out) for the latency baseline. */
  std::string ping_topic() const { return topic_prefix + "ping"; }
  std::string pong_topic() const { return topic_prefix + "pong"; }
  /** One-shot queries: QueryRequest in, QueryReply out. */
  std::string query_request_topic() const { return topic_prefix + "query/request"; }
  std::string query_reply_topic() const { return topic_prefix + "query/reply"; }
};

/** ROS 2 topics (rmw_cyclonedds naming). */
inline constexpr const char* kRosTfTopic = "rt/tf";
inline constexpr const char* kRosTfStaticTopic = "rt/tf_static";
inline constexpr const char* kRosJointStatesTopic = "rt/joint_states";
/** sensor_msgs/NavSatFix: GNSS drivers publish `fix` by default. */
inline constexpr const char* kRosNavSatFixName = "fix";

}  // namespace semap::dds
