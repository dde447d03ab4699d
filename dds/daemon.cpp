// SPDX-License-Identifier: Apache-2.0
// The daemon loop behind semapd (see daemon.h): one waitset over every
// update reader; each wake takes all samples, converts them at the edge,
// applies them to the semantic map (rules/semantic_map.h: the spatial
// engine and the rules; one batch per sample, or one per coalescing window with a
// per-sample fallback so a bad sample rejects only itself) and publishes the
// changes, the fact instances and the Status.
#include "dds/daemon.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <utility>
#include <vector>

#include "core/geometry/geometry_set.h"
#include "core/query/query.h"
#include "core/query/query_options.h"
#include "core/query/relation_spec.h"
#include "core/spatial/relation_test.h"
#include "dds/convert_internal.h"
#include "dds/dds_internal.h"
#include "incremental/engine.h"
#include "rules/semantic_map.h"

namespace semap::dds {
namespace {

using internal::Check;
using internal::Entity;
using internal::Qos;
using incremental::ChangeSet;
using incremental::UpdateBatch;

constexpr int kTakeChunk = 64;

// One sample on its way to the engine.
struct Pending {
  UpdateBatch batch;
  std::string what;
  dds_time_t stamp = 0;  // source timestamp: the order across topics
};

std::string JoinErrors(const std::vector<ErrorInfo>& errors) {
  std::string s;
  for (const ErrorInfo& e : errors) {
    if (!s.empty()) s += "; ";
    s += e.ToString();
  }
  return s;
}

bool TouchesInstances(const UpdateBatch& b) {
  for (const auto& u : b.updates) {
    if (std::holds_alternative<incremental::AddUpdate>(u.op) ||
        std::holds_alternative<incremental::RemoveUpdate>(u.op)) {
      return true;
    }
  }
  return false;
}

}  // namespace

class Daemon::Impl {
 public:
  Impl(const SceneDescription& scene, DaemonOptions options)
      : opt_(std::move(options)),
        map_(scene) {
    if (!opt_.log) {
      opt_.log = [](const std::string& s) {
        std::fprintf(stderr, "semapd: %s\n", s.c_str());
      };
    }
    const Endpoint& ep = opt_.endpoint;
    participant_ = Entity(dds_create_participant(ep.domain, nullptr, nullptr),
                          "dds_create_participant");
    const dds_entity_t pp = participant_.get();
    waitset_ = Entity(dds_create_waitset(pp), "dds_create_waitset");

    Qos stream;
    internal::SetReliableKeepAll(stream);
    Qos latched;
    internal::SetTransientLocal(latched, 1);

    auto topic = [&](const dds_topic_descriptor_t* d, const std::string& n) {
      topics_.push_back(internal::MakeTopic(pp, d, n));
      return topics_.back().get();
    };
    auto reader = [&](dds_entity_t t, const Qos& q) {
      readers_.push_back(Entity(dds_create_reader(pp, t, q.get(), nullptr),
                                "dds_create_reader"));
      const dds_entity_t r = readers_.back().get();
      const dds_entity_t cond = Check(
          dds_create_readcondition(r, DDS_ANY_STATE), "dds_create_readcondition");
      Check(dds_waitset_attach(waitset_.get(), cond, r), "dds_waitset_attach");
      return r;
    };
    auto writer = [&](dds_entity_t t, const Qos& q) {
      writers_.push_back(Entity(dds_create_writer(pp, t, q.get(), nullptr),
                                "dds_create_writer"));
      return writers_.back().get();
    };

    r_cmd_ = reader(topic(&semap_ObjectCommand_desc, ep.command_topic()), stream);
    r_pose_ = reader(topic(&semap_PoseUpdate_desc, ep.pose_topic()), stream);
    r_joints_ = reader(topic(&semap_JointUpdate_desc, ep.joints_topic()), stream);
    r_ping_ = reader(topic(&semap_PoseUpdate_desc, ep.ping_topic()), stream);
    w_pong_ = writer(topic(&semap_PoseUpdate_desc, ep.pong_topic()), stream);
    w_changes_ =
        writer(topic(&semap_RelationChange_desc, ep.changes_topic()), stream);
    {
      // One instance per fact; late joiners get every live instance.
      Qos facts;
      internal::SetTransientLocal(facts, 1);
      w_facts_ = writer(topic(&semap_RelationFact_desc, ep.facts_topic()), facts);
    }
    w_status_ = writer(topic(&semap_Status_desc, ep.status_topic()), latched);
    r_query_ = reader(
        topic(&semap_QueryRequest_desc, ep.query_request_topic()), stream);
    {
      // Keyed by client id, transient-local: a reply written before this
      // writer discovered the client's reader still reaches it.
      Qos replies;
      internal::SetTransientLocal(replies, 1);
      w_reply_ = writer(
          topic(&semap_QueryReply_desc, ep.query_reply_topic()), replies);
    }

    if (opt_.ros) {
      // rt/tf: tf2_ros DynamicListenerQoS (reliable, volatile, keep-last 100).
      Qos tf;
      dds_qset_reliability(tf.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(tf.get(), DDS_HISTORY_KEEP_LAST, 100);
      r_tf_ = reader(topic(&tf2_msgs_msg_dds__TFMessage__desc, kRosTfTopic), tf);
      // rt/tf_static: StaticListenerQoS (reliable, transient-local, 100).
      Qos tfs;
      internal::SetTransientLocal(tfs, 100);
      r_tfs_ = reader(
          topic(&tf2_msgs_msg_dds__TFMessage__desc, kRosTfStaticTopic), tfs);
      // rt/joint_states: best effort matches reliable and sensor-QoS
      // (best-effort) publishers alike; volatile, keep-last 10.
      Qos js;
      dds_qset_reliability(js.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(js.get(), DDS_HISTORY_KEEP_LAST, 10);
      r_js_ = reader(
          topic(&sensor_msgs_msg_dds__JointState__desc, kRosJointStatesTopic), js);
    }
    joint_index_.Rebuild(map_.engine().world());

    // The initial fact set (transient-local) and grounding (seq 0).
    const ChangeSet initial = map_.InitialGrounding();
    WaitForSubscribers();
    Publish(initial);
    WriteStatus();
  }

  void Run(const std::atomic<bool>& stop) {
    std::vector<Pending> pending;
    while (!stop.load()) {
      const dds_return_t n =
          dds_waitset_wait(waitset_.get(), nullptr, 0, DDS_MSECS(50));
      if (n < 0) {
        opt_.log(std::string("dds_waitset_wait failed: ") + dds_strretcode(-n));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      pending.clear();
      Collect(pending);
      if (opt_.coalesce_us > 0 && !pending.empty()) {
        const auto deadline = std::chrono::steady_clock::now() +
                              std::chrono::microseconds(opt_.coalesce_us);
        for (;;) {
          const auto left = deadline - std::chrono::steady_clock::now();
          if (left <= std::chrono::nanoseconds(0)) break;
          dds_waitset_wait(
              waitset_.get(), nullptr, 0,
              std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
          Collect(pending);
        }
      }
      if (pending.empty()) {
        if (status_dirty_) WriteStatus();
        continue;
      }
      Process(pending);
      WriteStatus();
    }
  }

  DaemonCounters counters() const {
    DaemonCounters c = c_;
    c.seq = map_.engine().seq();
    return c;
  }

 private:
  void WaitForSubscribers() {
    if (opt_.wait_subscribers <= 0) return;
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::milliseconds(opt_.wait_ms);
    for (;;) {
      dds_publication_matched_status_t st{};
      Check(dds_get_publication_matched_status(w_changes_, &st),
            "dds_get_publication_matched_status");
      if (st.current_count >= static_cast<uint32_t>(opt_.wait_subscribers)) {
        return;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        opt_.log("only " + std::to_string(st.current_count) + " of " +
                 std::to_string(opt_.wait_subscribers) +
                 " change subscribers matched; publishing anyway");
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  // Takes every available sample of `reader` (with loans) and hands each
  // valid one to f.
  template <class T, class F>
  void TakeAll(dds_entity_t reader, F&& f) {
    if (reader <= 0) return;
    void* samples[kTakeChunk];
    dds_sample_info_t infos[kTakeChunk];
    for (;;) {
      std::fill(std::begin(samples), std::end(samples), nullptr);
      const dds_return_t n =
          dds_take(reader, samples, infos, kTakeChunk, kTakeChunk);
      if (n < 0) {
        opt_.log(std::string("dds_take failed: ") + dds_strretcode(-n));
        return;
      }
      for (int i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          ++c_.samples;
          stamp_ = infos[i].source_timestamp;
          f(*static_cast<const T*>(samples[i]));
        }
      }
      if (n > 0) dds_return_loan(reader, samples, n);
      if (n < kTakeChunk) return;
    }
  }

  void Add(std::vector<Pending>& out, Expected<UpdateBatch> b,
           std::string what) {
    if (!b) {
      Reject(what, b.errors());
      return;
    }
    if (b->empty()) return;  // nothing for the map (tf/joint names ignored)
    out.push_back(Pending{std::move(b.value()), std::move(what), stamp_});
  }

  void Collect(std::vector<Pending>& out) {
    TakeAll<semap_PoseUpdate>(r_ping_, [&](const semap_PoseUpdate& s) {
      Write(w_pong_, &s, "dds_write(pong)");
    });
    // Queries see the world as it was when they arrived (before this
    // wake's updates).
    TakeAll<semap_QueryRequest>(r_query_, [&](const semap_QueryRequest& s) {
      Answer(s);
    });
    TakeAll<semap_ObjectCommand>(r_cmd_, [&](const semap_ObjectCommand& s) {
      Add(out, internal::ToBatch(s),
          "ObjectCommand " + internal::Str(s.op) + " \"" +
              internal::Str(s.name) + "\"");
    });
    TakeAll<semap_PoseUpdate>(r_pose_, [&](const semap_PoseUpdate& s) {
      Add(out, internal::ToBatch(s),
          "PoseUpdate \"" + internal::Str(s.frame) + "\"");
    });
    TakeAll<semap_JointUpdate>(r_joints_, [&](const semap_JointUpdate& s) {
      Add(out, internal::ToBatch(s),
          "JointUpdate \"" + internal::Str(s.instance) + "\"");
    });
    auto tf = [&](const tf2_msgs_msg_dds__TFMessage_& m) {
      Add(out, internal::TfToBatch(m, map_.engine().world(), &c_.ignored),
          "TFMessage");
    };
    TakeAll<tf2_msgs_msg_dds__TFMessage_>(r_tfs_, tf);
    TakeAll<tf2_msgs_msg_dds__TFMessage_>(r_tf_, tf);
    TakeAll<sensor_msgs_msg_dds__JointState_>(
        r_js_, [&](const sensor_msgs_msg_dds__JointState_& m) {
          Add(out, joint_index_.ToBatch(m, map_.engine().world(), &c_.ignored),
              "JointState");
        });
  }

  // Answers one query request; a bad request gets ok=false with the
  // message, never an exception out of the loop.
  void Answer(const semap_QueryRequest& req) {
    --c_.samples;  // not an update sample
    ++c_.queries;
    std::vector<std::string> names;  // keeps row strings alive
    std::vector<semap_QueryRow> rows;
    std::string error;
    bool ok = false;
    try {
      if (req.why != nullptr && req.why[0] != '\0') {
        const rules::Explanation e =
            map_.Why(rules::ParseFactName(internal::Str(req.why)));
        const std::string text = e.ToJson();
        WriteReply(req, true, error, rows, e.holds, text);
        return;
      }
      const World& world = map_.engine().world();
      const ParsedQuery parsed = ParseQueryOptions(
          world, internal::FromSample(req), OptionNames::kFields);
      std::vector<PairFact> facts;
      if (const auto* q = std::get_if<Query>(&parsed)) {
        facts = RunQuery(world, *q);
      } else {
        // Nearest: one row per subject, object empty, value the distance.
        for (const Neighbor& n : RunNearest(world, std::get<NearestQuery>(parsed))) {
          facts.push_back(PairFact{n.party, Party{}, n.distance, {}});
        }
      }
      names.reserve(facts.size() * 2);
      rows.reserve(facts.size());
      for (const PairFact& f : facts) {
        names.push_back(PartyName(world, f.subject));
        names.push_back(f.object.instance.is_valid()
                            ? PartyName(world, f.object)
                            : std::string());
      }
      for (size_t i = 0; i < facts.size(); ++i) {
        semap_QueryRow row{};
        row.subject = const_cast<char*>(names[2 * i].c_str());
        row.object = const_cast<char*>(names[2 * i + 1].c_str());
        row.has_value = facts[i].value.has_value();
        row.value = facts[i].value.value_or(0.0);
        row.label = const_cast<char*>(facts[i].label.c_str());
        rows.push_back(row);
      }
      ok = true;
      // `facts` must outlive the write (labels); write inside the scope.
      WriteReply(req, true, error, rows);
      return;
    } catch (const Error& e) {
      error = e.info().ToString();
    } catch (const std::exception& e) {
      error = std::string("query failed: ") + e.what();
    }
    ++c_.query_errors;
    opt_.log("QueryRequest " + std::to_string(req.request_id) + " from \"" +
             internal::Str(req.client_id) + "\" failed: " + error);
    rows.clear();
    WriteReply(req, ok, error, rows);
  }

  void WriteReply(const semap_QueryRequest& req, bool ok,
                  const std::string& error, std::vector<semap_QueryRow>& rows,
                  bool holds = false, const std::string& explanation = "") {
    semap_QueryReply r{};
    r.holds = holds;
    r.explanation = const_cast<char*>(explanation.c_str());
    r.request_id = req.request_id;
    r.client_id = req.client_id;
    r.ok = ok;
    r.error = const_cast<char*>(error.c_str());
    r.rows._length = r.rows._maximum = static_cast<uint32_t>(rows.size());
    r.rows._buffer = rows.empty() ? nullptr : rows.data();
    r.rows._release = false;
    Write(w_reply_, &r, "dds_write(QueryReply)");
  }

  void Process(std::vector<Pending>& pending) {
    // Samples of different topics come in reader order; the writers'
    // timestamps give the order in which they were sent.
    std::stable_sort(pending.begin(), pending.end(),
                     [](const Pending& a, const Pending& b) {
                       return a.stamp < b.stamp;
                     });
    if (opt_.coalesce_us > 0 && pending.size() > 1) {
      UpdateBatch merged;
      for (const Pending& p : pending) {
        merged.updates.insert(merged.updates.end(), p.batch.updates.begin(),
                              p.batch.updates.end());
      }
      Expected<ChangeSet> r = map_.Apply(merged);
      if (r) {
        c_.applied += pending.size();
        Applied(merged, r.value());
        return;
      }
      // Fall back to one batch per sample so only the bad ones are rejected.
    }
    for (const Pending& p : pending) {
      Expected<ChangeSet> r = map_.Apply(p.batch);
      if (!r) {
        Reject(p.what, r.errors());
        continue;
      }
      ++c_.applied;
      Applied(p.batch, r.value());
    }
  }

  void Applied(const UpdateBatch& b, const ChangeSet& cs) {
    ++c_.batches;
    if (TouchesInstances(b)) joint_index_.Rebuild(map_.engine().world());
    Publish(cs);
  }

  void Reject(const std::string& what, const std::vector<ErrorInfo>& errors) {
    ++c_.rejected;
    last_error_ = what + " rejected: " + JoinErrors(errors);
    opt_.log(last_error_);
    status_dirty_ = true;
  }

  void Write(dds_entity_t w, const void* sample, const char* call) {
    const dds_return_t rc = dds_write(w, sample);
    if (rc < 0) {
      ++c_.write_errors;
      opt_.log(std::string(call) + " failed: " + dds_strretcode(-rc));
    }
  }

  void Publish(const ChangeSet& cs) {
    for (ChangeLine line : cs.changes) {
      line.seq = cs.seq;
      const semap_RelationChange s = internal::ToSample(line);
      Write(w_changes_, &s, "dds_write(RelationChange)");
      ++c_.changes;
      const semap_RelationFact f = internal::ToFactSample(line);
      if (line.op == '-') {
        const dds_return_t rc = dds_dispose(w_facts_, &f);
        if (rc < 0) {
          ++c_.write_errors;
          opt_.log(std::string("dds_dispose(RelationFact) failed: ") +
                   dds_strretcode(-rc));
        }
      } else {
        Write(w_facts_, &f, "dds_write(RelationFact)");
      }
    }
    status_dirty_ = true;
  }

  void WriteStatus() {
    semap_Status s{};
    s.seq = map_.engine().seq();
    s.applied = c_.applied;
    s.rejected = c_.rejected;
    s.ignored = c_.ignored;
    s.last_error = const_cast<char*>(last_error_.c_str());
    Write(w_status_, &s, "dds_write(Status)");
    status_dirty_ = false;
  }

  DaemonOptions opt_;
  rules::SemanticMap map_;
  internal::JointIndex joint_index_;
  DaemonCounters c_;
  std::string last_error_;
  bool status_dirty_ = false;
  dds_time_t stamp_ = 0;  // source timestamp of the sample being converted

  // The participant is declared before its children, so they are deleted
  // first and it last.
  Entity participant_;
  Entity waitset_;
  std::vector<Entity> topics_;
  std::vector<Entity> readers_;
  std::vector<Entity> writers_;
  dds_entity_t r_cmd_ = 0, r_pose_ = 0, r_joints_ = 0, r_ping_ = 0;
  dds_entity_t r_tf_ = 0, r_tfs_ = 0, r_js_ = 0;
  dds_entity_t w_pong_ = 0, w_changes_ = 0, w_facts_ = 0, w_status_ = 0;
  dds_entity_t r_query_ = 0, w_reply_ = 0;
};

Daemon::Daemon(const SceneDescription& scene, DaemonOptions options)
    : impl_(std::make_unique<Impl>(scene, std::move(options))) {}
Daemon::Daemon(Daemon&&) noexcept = default;
Daemon& Daemon::operator=(Daemon&&) noexcept = default;
Daemon::~Daemon() = default;

void Daemon::Run(const std::atomic<bool>& stop) { impl_->Run(stop); }
DaemonCounters Daemon::counters() const { return impl_->counters(); }

}  // namespace semap::dds
