// SPDX-License-Identifier: Apache-2.0
// Internal to dds/: RAII over Cyclone DDS entity handles, the return-code
// check that turns every negative dds_return_t into a semap Error naming the
// call, QoS helpers, the participant of an endpoint and topics. Includes
// <dds/dds.h>; never include this from outside dds/.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <string>
#include <utility>

#include "core/common/error.h"
#include "dds/topics.h"

namespace semap::dds::internal {

/** Throws Error(kInvalidState) `dds: <call>: <dds_strretcode>` when rc < 0;
 * returns rc otherwise (handles are positive). */
inline dds_return_t Check(dds_return_t rc, const char* call) {
  if (rc < 0) {
    throw Error(ErrorCode::kInvalidState, "dds",
                std::string(call) + " failed: " + dds_strretcode(-rc));
  }
  return rc;
}

/** Owns one entity handle; deleting it deletes its children. Move-only. */
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle, const char* call)
      : handle_(Check(handle, call)) {}
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      Reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  ~Entity() { Reset(); }

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  void Reset() {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

/** Owns a dds_qos_t. Move-only. */
class Qos {
 public:
  Qos() : qos_(dds_create_qos()) {}
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  ~Qos() { dds_delete_qos(qos_); }
  dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

/** Reliable, volatile, keep-all: lossless streams (updates, changes). */
inline void SetReliableKeepAll(const Qos& q) {
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
}

/** Reliable, transient-local, keep-last `depth` per instance, with the
 * durability-service history set alike (what late joiners get). */
inline void SetTransientLocal(const Qos& q, int depth) {
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_durability_service(q.get(), 0, DDS_HISTORY_KEEP_LAST, depth,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED);
}

/** The participant of an endpoint on its domain: with the DDS Security
 * properties of its identity when it names a security directory
 * (security.cpp), plain otherwise. @throws Error kFileNotFound for a
 * missing security file, kInvalidState when Cyclone refuses. */
Entity CreateParticipant(const Endpoint& endpoint);

/** Creates a topic of a generated type. */
inline Entity MakeTopic(dds_entity_t participant,
                        const dds_topic_descriptor_t* desc,
                        const std::string& name) {
  return Entity(dds_create_topic(participant, desc, name.c_str(), nullptr,
                                 nullptr),
                "dds_create_topic");
}

/** Sets a string field of a sample the application owns (freed by
 * dds_sample_free / the *_free helpers). */
inline char* DupString(const std::string& s) { return dds_string_dup(s.c_str()); }

inline std::string Str(const char* s) { return s ? std::string(s) : std::string(); }

/** CLOCK_MONOTONIC in nanoseconds. */
int64_t MonotonicNs();

}  // namespace semap::dds::internal
