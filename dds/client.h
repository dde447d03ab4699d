// SPDX-License-Identifier: Apache-2.0
// The client side of semapd's topics in semap value types, for examples,
// tests and benches (which may not include DDS headers): publish updates
// (UpdateBatch, or ROS 2 tf / joint states), follow the change stream, the
// current fact set and the daemon's Status, and a plain ping for the
// latency baseline. Every DDS failure throws Error(kInvalidState) naming the
// call and dds_strretcode.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "core/query/query_options.h"
#include "core/query/relation_spec.h"
#include "dds/topics.h"
#include "incremental/update_batch.h"

namespace semap::dds {

/** Publishes updates on the pose / joints / gnss / command / batch topics.
 * Move-only. */
class UpdatePublisher {
 public:
  explicit UpdatePublisher(const Endpoint& endpoint);
  UpdatePublisher(const UpdatePublisher&) = delete;
  UpdatePublisher& operator=(const UpdatePublisher&) = delete;
  UpdatePublisher(UpdatePublisher&&) noexcept;
  UpdatePublisher& operator=(UpdatePublisher&&) noexcept;
  ~UpdatePublisher();

  /** Waits until the daemon's readers of all five topics matched.
   * @returns false on timeout. */
  bool WaitForDaemon(int timeout_ms);
  /**
   * Publishes the batch: one update as one sample on its topic (pose,
   * joints, gnss fix, add / remove / reparent command; an rpy pose is sent
   * as a quaternion), several as one Batch sample, which the daemon applies
   * as one batch, all or nothing. A command, alone or in a batch, waits for
   * its acknowledgement, so a later pose of an added instance is never
   * taken before the add.
   * @throws Error kUnsupported for relation updates, kInvalidState for DDS.
   */
  void Publish(const incremental::UpdateBatch& batch);
  void PublishPose(const std::string& frame, const std::array<double, 3>& xyz,
                   const std::array<double, 4>& quat_xyzw);
  /** One GnssFix sample (the `gnss` line of an update stream). */
  void PublishGnss(const std::string& frame, const GnssFix& fix);
  /** Waits until every reader acknowledged what was written. */
  bool WaitForAcks(int timeout_ms);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/** The daemon's Status sample. Copyable value type. */
struct DaemonStatus {
  uint64_t seq = 0;
  uint64_t applied = 0;
  uint64_t rejected = 0;
  uint64_t ignored = 0;
  std::string last_error;
};

/** Follows the change stream and the Status topic. Move-only. */
class ChangeSubscriber {
 public:
  explicit ChangeSubscriber(const Endpoint& endpoint);
  ChangeSubscriber(const ChangeSubscriber&) = delete;
  ChangeSubscriber& operator=(const ChangeSubscriber&) = delete;
  ChangeSubscriber(ChangeSubscriber&&) noexcept;
  ChangeSubscriber& operator=(ChangeSubscriber&&) noexcept;
  ~ChangeSubscriber();

  /** Waits until the daemon's change writer matched. @returns false on
   * timeout. */
  bool WaitForDaemon(int timeout_ms);
  /** Waits up to timeout_us for change lines; returns those that arrived
   * (in order; possibly none). */
  std::vector<ChangeLine> Take(int64_t timeout_us);
  /** The latest Status, if any arrived. */
  std::optional<DaemonStatus> Status();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/** Mirrors the current fact set (transient-local: a late joiner starts with
 * every live fact). Move-only. */
class FactSubscriber {
 public:
  using Key = std::tuple<std::string, std::string, std::string>;

  explicit FactSubscriber(const Endpoint& endpoint);
  FactSubscriber(const FactSubscriber&) = delete;
  FactSubscriber& operator=(const FactSubscriber&) = delete;
  FactSubscriber(FactSubscriber&&) noexcept;
  FactSubscriber& operator=(FactSubscriber&&) noexcept;
  ~FactSubscriber();

  /** Waits up to timeout_us for fact samples and applies them (writes add
   * or update, disposes remove). @returns how many samples arrived. */
  int Update(int64_t timeout_us);
  /** The mirrored facts keyed (rel, subject, object), as `+` lines. */
  const std::map<Key, ChangeLine>& facts() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/** One geometry_msgs/TransformStamped. */
struct RosTransform {
  std::string parent;  // header.frame_id
  std::string child;   // child_frame_id
  std::array<double, 3> xyz{0, 0, 0};
  std::array<double, 4> quat_xyzw{0, 0, 0, 1};
};

/** Publishes ROS 2 messages exactly as rmw_cyclonedds does: rt/tf
 * (reliable, volatile, keep-last 100), rt/tf_static (reliable,
 * transient-local, keep-last 1), rt/joint_states (reliable, volatile,
 * keep-last 10), on the endpoint's domain (its topic prefix is not used).
 * Move-only. */
class RosPublisher {
 public:
  explicit RosPublisher(const Endpoint& endpoint);
  RosPublisher(const RosPublisher&) = delete;
  RosPublisher& operator=(const RosPublisher&) = delete;
  RosPublisher(RosPublisher&&) noexcept;
  RosPublisher& operator=(RosPublisher&&) noexcept;
  ~RosPublisher();

  bool WaitForSubscribers(int timeout_ms);
  /** One tf2_msgs/TFMessage. */
  void PublishTf(const std::vector<RosTransform>& transforms, bool is_static);
  /** One sensor_msgs/JointState (positions only). */
  void PublishJointState(const std::vector<std::string>& names,
                         const std::vector<double>& positions);
  /** Waits until `count` readers of rt/fix (semapd's default GNSS topic)
   * matched. @returns false on timeout. */
  bool WaitForNavSatSubscribers(int timeout_ms, int count = 1);
  /** One sensor_msgs/NavSatFix on rt/fix: header.frame_id `frame`, the
   * fix (latitude, longitude, altitude; NaN altitude: none), `status`
   * (NavSatStatus: -1 no fix, 0 fix, 1 SBAS, 2 GBAS), covariance unknown. */
  void PublishNavSatFix(const std::string& frame, double lat, double lon,
                        double alt, int status);
  bool WaitForAcks(int timeout_ms);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/** Plain DDS ping through the daemon's echo (a PoseUpdate sample, as the
 * pose topic's), the baseline of the end-to-end latency. Move-only. */
class Pinger {
 public:
  explicit Pinger(const Endpoint& endpoint);
  Pinger(const Pinger&) = delete;
  Pinger& operator=(const Pinger&) = delete;
  Pinger(Pinger&&) noexcept;
  Pinger& operator=(Pinger&&) noexcept;
  ~Pinger();

  bool WaitForDaemon(int timeout_ms);
  /** Sends one sample and waits for the echo. @returns the round trip in
   * microseconds, or nothing on timeout. */
  std::optional<double> RoundTrip(int64_t timeout_us);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/** One answered pair, with party names as `semap query` prints them. */
struct QueryRowValue {
  std::string subject;
  std::string object;
  std::optional<double> value;
  std::string label;
};

/** semapd's answer: ok with rows, or !ok with the Engine's / parser's
 * message (unknown class, bad kind, ...). */
struct QueryAnswer {
  bool ok = false;
  std::string error;
  std::vector<QueryRowValue> rows;
  bool holds = false;       // why requests
  std::string explanation;  // why requests: `semap why --json`'s object
  std::string intervals;    // history requests: `semap history --json`'s lines
  /** The seq of the world the answer was computed on. */
  uint64_t seq = 0;
};

/** Asks semapd one-shot queries over DDS (request / reply with matching
 * request id and client id). Move-only. */
class QueryClient {
 public:
  /** client_id: empty picks a unique one (pid and address). */
  explicit QueryClient(const Endpoint& endpoint, std::string client_id = "");
  QueryClient(const QueryClient&) = delete;
  QueryClient& operator=(const QueryClient&) = delete;
  QueryClient(QueryClient&&) noexcept;
  QueryClient& operator=(QueryClient&&) noexcept;
  ~QueryClient();

  /** Waits until the daemon's request reader and reply writer matched.
   * @returns false on timeout. */
  bool WaitForDaemon(int timeout_ms);
  /** Sends one request and waits for its reply.
   * @returns nothing on timeout. */
  std::optional<QueryAnswer> Ask(const QueryOptions& request,
                                 int timeout_ms);
  /** Asks why a fact holds (`Office(room_4)`), as `semap why`.
   * @returns nothing on timeout. */
  std::optional<QueryAnswer> Why(const std::string& fact, int timeout_ms);
  /** Asks for fact intervals (semapd --store), as `semap history`: `filter`
   * is the JSON object of QueryRequest.history.
   * @returns nothing on timeout. */
  std::optional<QueryAnswer> History(const std::string& filter, int timeout_ms);
  const std::string& client_id() const;

 private:
  std::optional<QueryAnswer> Send(const QueryOptions& q, const std::string& why,
                                  int timeout_ms,
                                  const std::string& history = "");
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/** CLOCK_MONOTONIC in nanoseconds (the clock of PoseUpdate.stamp). */
int64_t MonotonicNanoseconds();

}  // namespace semap::dds
