// SPDX-License-Identifier: Apache-2.0
// The daemon loop behind semapd (see daemon.h): one waitset over every
// update reader; each wake takes all samples, converts them at the edge,
// applies them to the semantic map (rules/semantic_map.h: the spatial
// engine and the rules; one batch per sample, or one per coalescing window with a
// per-sample fallback so a bad sample rejects only itself) and publishes the
// changes, the fact instances and the Status. Pair and nearest queries go
// to the query thread, which keeps a replica of the world (an Engine over
// the same scene with only the `bind` specs, whose facts reparent frames)
// and applies to it every accepted batch, in order, before it answers: an
// answer is computed on the world exactly as it stood after one seq, which
// the reply carries, and the update loop never waits for it.
#include "dds/daemon.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/geometry/geometry_set.h"
#include "core/query/query.h"
#include "core/query/query_options.h"
#include "core/query/relation_spec.h"
#include "core/scene/scene_world.h"
#include "core/spatial/relation_test.h"
#include "dds/convert_internal.h"
#include "dds/dds_internal.h"
#include "dds/viz.h"
#include "incremental/checkpoint.h"
#include "incremental/engine.h"
#include "incremental/journal.h"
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

// A pair or nearest query on its way to the query thread.
struct QueryJob {
  uint64_t request_id = 0;
  std::string client_id;
  QueryOptions options;
  std::string history;  // a history request's JSON filter (else empty)
};

// The scene's specs that reparent frames: the replica needs their facts.
std::vector<RelationSpecDesc> BindSpecs(const SceneDescription& scene) {
  std::vector<RelationSpecDesc> out;
  for (const RelationSpecDesc& d : scene.relations) {
    if (d.bind.value_or(false)) out.push_back(d);
  }
  return out;
}

// Batches the replica lags behind before the query thread is woken to
// catch up (it also catches up every kCatchUpMs and before every answer).
constexpr size_t kCatchUpBatches = 256;
constexpr int kCatchUpMs = 20;

// The derived-class changes among change lines (unary lines: `+ Office
// room_4`); spec facts always have an object.
std::vector<incremental::ClassChange> DerivedClassChanges(
    const std::vector<ChangeLine>& lines) {
  std::vector<incremental::ClassChange> out;
  for (const ChangeLine& l : lines) {
    if (l.object.empty() && (l.op == '+' || l.op == '-')) {
      out.push_back({l.subject, l.rel, l.op == '+'});
    }
  }
  return out;
}

// A round hook that hands the engine `changes` once (none: no hook).
incremental::RoundHook ClassesOnce(std::vector<incremental::ClassChange> changes) {
  if (changes.empty()) return incremental::RoundHook();
  auto pending =
      std::make_shared<std::vector<incremental::ClassChange>>(std::move(changes));
  return [pending](const std::vector<ChangeLine>&,
                   const std::vector<ChangeLine>&) {
    return std::exchange(*pending, {});
  };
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

// A sample as the intake thread takes it: a batch (semap's topics, or the
// reason it is none), or a TFMessage's transforms or a JointState's values
// (converted against the world when applied).
struct Intake {
  enum class Kind { kBatch, kTf, kJointState, kNavSatFix };
  Kind kind = Kind::kBatch;
  Expected<UpdateBatch> batch = UpdateBatch();
  std::vector<internal::TfTransform> tf;  // a superseded one has no child
  internal::JointStateValues joints;
  internal::NavSatFixValues fix;
  std::string what;
  dds_time_t stamp = 0;
};

// Samples queued before the intake thread stops taking reliable topics.
constexpr size_t kIntakeMax = 100000;

// An accepted batch for the query thread's replica, with the changes of
// derived classes (`Office(room_4)`) the rules made in it.
struct ReplicaBatch {
  UpdateBatch batch;
  std::vector<incremental::ClassChange> classes;
};

class Daemon::Impl {
 public:
  // What the map starts from: built from a scene, or a store's.
  struct Source {
    rules::SemanticMap map;
    SceneDescription base;
    std::optional<store::Store> store;
  };
  static Source FromStore(store::Opened opened) {
    SceneDescription base = opened.store.base();
    return Source{std::move(opened.map), std::move(base),
                  std::move(opened.store)};
  }

  Impl(const SceneDescription& scene, DaemonOptions options)
      : Impl(Source{rules::SemanticMap(scene), scene, std::nullopt},
             std::move(options)) {}

  Impl(store::Opened opened, DaemonOptions options)
      : Impl(FromStore(std::move(opened)), std::move(options)) {}

  Impl(Source source, DaemonOptions options)
      : opt_(std::move(options)),
        map_(std::move(source.map)),
        base_(std::move(source.base)),
        store_(std::move(source.store)),
        store_path_(store_ ? store_->path() : std::string()),
        replica_start_(incremental::TakeCheckpoint(base_, map_.engine())),
        replica_classes_(DerivedClassChanges(map_.DerivedFacts())) {
    if (!opt_.log) {
      opt_.log = [](const std::string& s) {
        std::fprintf(stderr, "semapd: %s\n", s.c_str());
      };
    }
    // Both threads log: one line at a time.
    opt_.log = [log = std::move(opt_.log), this](const std::string& s) {
      std::lock_guard<std::mutex> lock(log_mu_);
      log(s);
    };
    const Endpoint& ep = opt_.endpoint;
    participant_ = internal::CreateParticipant(ep);
    const dds_entity_t pp = participant_.get();
    waitset_ = Entity(dds_create_waitset(pp), "dds_create_waitset");
    intake_waitset_ = Entity(dds_create_waitset(pp), "dds_create_waitset");
    intake_guard_ =
        Entity(dds_create_guardcondition(pp), "dds_create_guardcondition");
    Check(dds_waitset_attach(waitset_.get(), intake_guard_.get(), 0),
          "dds_waitset_attach");

    Qos stream;
    internal::SetReliableKeepAll(stream);
    Qos latched;
    internal::SetTransientLocal(latched, 1);

    auto topic = [&](const dds_topic_descriptor_t* d, const std::string& n) {
      topics_.push_back(internal::MakeTopic(pp, d, n));
      return topics_.back().get();
    };
    // Update readers wake the intake thread; ping and query readers the
    // update loop.
    auto reader = [&](dds_entity_t t, const Qos& q, bool update = true) {
      readers_.push_back(Entity(dds_create_reader(pp, t, q.get(), nullptr),
                                "dds_create_reader"));
      const dds_entity_t r = readers_.back().get();
      const dds_entity_t cond = Check(
          dds_create_readcondition(r, DDS_ANY_STATE), "dds_create_readcondition");
      Check(dds_waitset_attach(update ? intake_waitset_.get() : waitset_.get(),
                               cond, r),
            "dds_waitset_attach");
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
    r_gnss_ = reader(topic(&semap_GnssFix_desc, ep.gnss_topic()), stream);
    r_batch_ = reader(topic(&semap_Batch_desc, ep.batch_topic()), stream);
    r_ping_ =
        reader(topic(&semap_PoseUpdate_desc, ep.ping_topic()), stream, false);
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
        topic(&semap_QueryRequest_desc, ep.query_request_topic()), stream,
        false);
    {
      // Keyed by client id, transient-local: a reply written before this
      // writer discovered the client's reader still reaches it.
      Qos replies;
      internal::SetTransientLocal(replies, 1);
      w_reply_ = writer(
          topic(&semap_QueryReply_desc, ep.query_reply_topic()), replies);
    }

    if (opt_.ros) {
      // rt/tf: matches tf2_ros's publishers (reliable, volatile); where
      // tf2_ros's listener keeps the last 100, this reader keeps every
      // sample until the intake thread takes it (history is not part of
      // QoS matching), so a burst is never cut to its last 100.
      Qos tf;
      dds_qset_reliability(tf.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(tf.get(), DDS_HISTORY_KEEP_ALL, 0);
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
      // The NavSatFix topic: as rt/joint_states (GNSS drivers publish with
      // the default or the sensor-data QoS).
      r_navsat_ = reader(topic(&sensor_msgs_msg_dds__NavSatFix__desc,
                               "rt/" + opt_.navsat_topic),
                         js);
    }
    joint_index_.Rebuild(map_.engine().world());

    // The initial fact set (transient-local) and grounding (seq 0); a
    // reopened store's map publishes its fact set only: its change stream
    // goes on with the next batch's seq.
    ChangeSet initial = map_.InitialGrounding();
    WaitForSubscribers();
    if (map_.engine().seq() == 0) {
      Publish(initial);
    } else {
      initial.seq = map_.engine().seq();
      PublishFacts(initial);
    }
    StartViz(initial);
    if (opt_.observe) opt_.observe(map_.engine().world(), nullptr, initial);
    WriteStatus();
    if (opt_.fail_evaluation > 0) InjectKernelFailure(opt_.fail_evaluation);
    query_thread_ = std::thread([this] { QueryLoop(); });
    intake_thread_ = std::thread([this] { IntakeLoop(); });
  }

  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  ~Impl() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_queries_ = true;
    }
    cv_.notify_one();
    if (query_thread_.joinable()) query_thread_.join();
    {
      std::lock_guard<std::mutex> lock(intake_mu_);
      stop_intake_ = true;
    }
    intake_space_.notify_one();
    if (intake_thread_.joinable()) intake_thread_.join();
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
      dds_take_guardcondition(intake_guard_.get(), nullptr);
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
        if (viz_) viz_->Tick(map_.engine().world());
        continue;
      }
      Process(pending);
      WriteStatus();
      if (viz_) viz_->Tick(map_.engine().world());
    }
  }

  std::optional<maps::OccupancyGrid> navmap_grid(size_t level) const {
    return viz_ ? viz_->CopyGrid(level) : std::nullopt;
  }

  DaemonCounters counters() const {
    DaemonCounters c = c_;
    c.seq = map_.engine().seq();
    c.markers = viz_ ? viz_->markers_written() : 0;
    c.map_cells = viz_ ? viz_->map_cells_written() : 0;
    c.samples = samples_.load();
    c.coalesced = coalesced_.load();
    c.queries = queries_.load();
    c.query_errors = query_errors_.load();
    c.write_errors = write_errors_.load();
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
          f(*static_cast<const T*>(samples[i]), infos[i].source_timestamp);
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

  // The update loop's readers (pings, queries), then what the intake
  // thread took, converted against the current world.
  void Collect(std::vector<Pending>& out) {
    TakeAll<semap_PoseUpdate>(r_ping_, [&](const semap_PoseUpdate& s, dds_time_t) {
      Write(w_pong_, &s, "dds_write(pong)");
    });
    // Queries see the world as it was when they arrived (before this
    // wake's updates).
    TakeAll<semap_QueryRequest>(r_query_, [&](const semap_QueryRequest& s, dds_time_t) {
      Answer(s);
    });
    std::deque<Intake> taken;
    {
      std::lock_guard<std::mutex> lock(intake_mu_);
      taken.swap(intake_);
      intake_tf_.clear();
    }
    intake_space_.notify_one();
    for (Intake& in : taken) {
      stamp_ = in.stamp;
      switch (in.kind) {
        case Intake::Kind::kBatch:
          Add(out, std::move(in.batch), std::move(in.what));
          break;
        case Intake::Kind::kTf: {
          const size_t before = in.tf.size();
          std::erase_if(in.tf, [](const internal::TfTransform& t) {
            return t.child.empty();  // superseded (coalesced)
          });
          if (in.tf.empty() && before > 0) break;
          Add(out, internal::TfToBatch(in.tf, map_.engine().world(), &c_.ignored),
              std::move(in.what));
          break;
        }
        case Intake::Kind::kJointState:
          Add(out,
              joint_index_.ToBatch(in.joints, map_.engine().world(), &c_.ignored),
              std::move(in.what));
          break;
        case Intake::Kind::kNavSatFix:
          Add(out,
              internal::NavSatFixToBatch(in.fix, map_.engine().world(), &c_.ignored),
              std::move(in.what));
          break;
      }
    }
  }

  // ---- The intake thread ----------------------------------------------------

  // Takes the update topics' samples as they arrive into a queue (so that a
  // keep-last reader such as rt/tf never overflows while a batch is being
  // applied), converted as far as they can be without the world. When the
  // queue is full, reliable keep-all topics wait in DDS (nothing is lost);
  // a transform of a frame whose earlier transform is still queued
  // supersedes it (latest pose wins), counted as coalesced.
  void IntakeLoop() {
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(intake_mu_);
        if (stop_intake_) return;
      }
      const dds_return_t n = dds_waitset_wait(intake_waitset_.get(), nullptr,
                                              0, DDS_MSECS(50));
      if (n < 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      bool full;
      {
        std::lock_guard<std::mutex> lock(intake_mu_);
        full = intake_.size() >= kIntakeMax;
      }
      std::vector<Intake> got;
      auto batch = [&](Expected<UpdateBatch> b, std::string what, dds_time_t t) {
        Intake in;
        in.kind = Intake::Kind::kBatch;
        in.batch = std::move(b);
        in.what = std::move(what);
        in.stamp = t;
        got.push_back(std::move(in));
      };
      if (!full) {
        TakeAll<semap_ObjectCommand>(r_cmd_, [&](const semap_ObjectCommand& s, dds_time_t t) {
          batch(internal::ToBatch(s),
                "ObjectCommand " + internal::Str(s.op) + " \"" +
                    internal::Str(s.name) + "\"",
                t);
        });
        TakeAll<semap_Batch>(r_batch_, [&](const semap_Batch& s, dds_time_t t) {
          batch(internal::ToBatch(s),
                "Batch of " + std::to_string(internal::Str(s.order).size()) + " updates",
                t);
        });
        TakeAll<semap_PoseUpdate>(r_pose_, [&](const semap_PoseUpdate& s, dds_time_t t) {
          batch(internal::ToBatch(s), "PoseUpdate \"" + internal::Str(s.frame) + "\"", t);
        });
        TakeAll<semap_JointUpdate>(r_joints_, [&](const semap_JointUpdate& s, dds_time_t t) {
          batch(internal::ToBatch(s),
                "JointUpdate \"" + internal::Str(s.instance) + "\"", t);
        });
        TakeAll<semap_GnssFix>(r_gnss_, [&](const semap_GnssFix& s, dds_time_t t) {
          batch(internal::ToBatch(s), "GnssFix \"" + internal::Str(s.frame) + "\"", t);
        });
      }
      auto tf = [&](const tf2_msgs_msg_dds__TFMessage_& m, dds_time_t t) {
        Intake in;
        in.kind = Intake::Kind::kTf;
        in.tf = internal::DecodeTf(m);
        in.what = "TFMessage";
        in.stamp = t;
        got.push_back(std::move(in));
      };
      TakeAll<tf2_msgs_msg_dds__TFMessage_>(r_tfs_, tf);
      TakeAll<tf2_msgs_msg_dds__TFMessage_>(r_tf_, tf);
      TakeAll<sensor_msgs_msg_dds__JointState_>(
          r_js_, [&](const sensor_msgs_msg_dds__JointState_& m, dds_time_t t) {
            Intake in;
            in.kind = Intake::Kind::kJointState;
            in.joints = internal::DecodeJointState(m);
            in.what = "JointState";
            in.stamp = t;
            got.push_back(std::move(in));
          });
      TakeAll<sensor_msgs_msg_dds__NavSatFix_>(
          r_navsat_, [&](const sensor_msgs_msg_dds__NavSatFix_& m, dds_time_t t) {
            Intake in;
            in.kind = Intake::Kind::kNavSatFix;
            in.fix = internal::DecodeNavSatFix(m);
            in.what = "NavSatFix \"" + in.fix.frame + "\"";
            in.stamp = t;
            got.push_back(std::move(in));
          });
      if (got.empty()) {
        if (full) {
          std::unique_lock<std::mutex> lock(intake_mu_);
          intake_space_.wait_for(lock, std::chrono::milliseconds(20), [this] {
            return stop_intake_ || intake_.size() < kIntakeMax;
          });
        }
        continue;
      }
      samples_ += got.size();
      {
        std::lock_guard<std::mutex> lock(intake_mu_);
        for (Intake& in : got) Enqueue(std::move(in));
      }
      dds_set_guardcondition(intake_guard_.get(), true);
    }
  }

  // Appends under intake_mu_; a transform supersedes the queued one of the
  // same (parent, child).
  void Enqueue(Intake in) {
    if (in.kind == Intake::Kind::kTf) {
      for (size_t k = 0; k < in.tf.size(); ++k) {
        const std::string key = in.tf[k].parent + '\0' + in.tf[k].child;
        auto [it, fresh] =
            intake_tf_.try_emplace(key, std::make_pair(intake_.size(), k));
        if (!fresh) {
          internal::TfTransform& old = intake_[it->second.first].tf[it->second.second];
          old.child.clear();
          ++coalesced_;
          it->second = {intake_.size(), k};
        }
      }
    }
    intake_.push_back(std::move(in));
  }

  // The test seam of DaemonOptions::fail_evaluation. The engine inside the
  // map is not const; SemanticMap hands out only a const view of it.
  void InjectKernelFailure(uint64_t n) {
    auto& engine = const_cast<incremental::Engine&>(map_.engine());
    engine.SetEvaluationHookForTesting(
        [n, count = uint64_t{0}](const RelationSpec& spec, const Party&,
                                 const Party&) mutable {
          if (++count == n) {
            throw std::runtime_error(std::string("injected failure of the ") +
                                     ToString(spec.test) + " kernel");
          }
        });
  }

  // A `why` request is answered here, from the map (the rules live in the
  // update loop; an explanation reads a few facts). Pair and nearest
  // queries go to the query thread.
  void Answer(const semap_QueryRequest& req) {
    if (req.why == nullptr || req.why[0] == '\0') {
      QueryJob job;
      job.request_id = req.request_id;
      job.client_id = internal::Str(req.client_id);
      job.options = internal::FromSample(req);
      job.history = internal::Str(req.history);
      {
        std::lock_guard<std::mutex> lock(mu_);
        jobs_.push_back(std::move(job));
      }
      cv_.notify_one();
      return;
    }
    ++queries_;
    const uint64_t seq = map_.engine().seq();
    std::vector<semap_QueryRow> rows;
    std::string error;
    try {
      const rules::Explanation e =
          map_.Why(rules::ParseFactName(internal::Str(req.why)));
      const std::string text = e.ToJson();
      WriteReply(req.request_id, req.client_id, true, error, rows, seq,
                 e.holds, text);
      return;
    } catch (const Error& e) {
      error = e.info().ToString();
    } catch (const std::exception& e) {
      error = std::string("query failed: ") + e.what();
    }
    QueryFailed(req.request_id, req.client_id, error, seq);
  }

  // ---- The query thread ---------------------------------------------------

  // Applies the accepted batches to the replica as they come (woken every
  // kCatchUpBatches, or after kCatchUpMs) and answers each query after
  // catching up with every batch accepted before it.
  void QueryLoop() {
    // Built here, not before the readers exist: startup takes no longer.
    // The map was built from the same scene, so this cannot fail.
    // It starts where the map did (a reopened store's map at its seq), with
    // the facts of the specs that bind, so it binds as the map does.
    incremental::Checkpoint& start = replica_start_;
    const std::vector<RelationSpecDesc> binds = BindSpecs(start.scene);
    incremental::ResumePoint resume;
    resume.seq = start.resume.seq;
    for (ChangeLine& f : start.resume.facts) {
      for (const RelationSpecDesc& d : binds) {
        if (d.name == f.rel) resume.facts.push_back(std::move(f));
      }
    }
    replica_.emplace(incremental::RestoreWorld(start), binds,
                     ClassesOnce(std::move(replica_classes_)), resume);
    replica_start_ = incremental::Checkpoint();
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      cv_.wait_for(lock, std::chrono::milliseconds(kCatchUpMs), [&] {
        return stop_queries_ || !jobs_.empty() ||
               batches_.size() >= kCatchUpBatches;
      });
      if (stop_queries_) return;
      std::deque<ReplicaBatch> batches;
      batches.swap(batches_);
      std::optional<QueryJob> job;
      if (!jobs_.empty()) {
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      lock.unlock();
      for (ReplicaBatch& b : batches) {
        // The map accepted it on the same world, so the replica does too;
        // the derived classes the rules gave it follow in one round.
        const Expected<ChangeSet> r =
            replica_->Apply(b.batch, ClassesOnce(std::move(b.classes)));
        if (!r) {
          opt_.log("query replica rejected an accepted batch (queries may "
                   "now disagree with the map): " +
                   JoinErrors(r.errors()));
        }
      }
      if (job) AnswerQuery(*job);
      lock.lock();
    }
  }

  // Refuses a pair query with more pairs than options.query_max_pairs.
  void CheckWork(const World& world, const Query& q) const {
    if (opt_.query_max_pairs == 0) return;
    auto parties = [&](Selector side) -> uint64_t {
      std::sort(side.names.begin(), side.names.end());  // Matches() wants it
      return SideParties(world, side).size();
    };
    const uint64_t s = parties(q.subject);
    const uint64_t o = parties(q.object);
    if (s * o <= opt_.query_max_pairs) return;
    throw Error(ErrorCode::kTooLarge, "query",
                std::to_string(s) + " subject x " + std::to_string(o) +
                    " object parties = " + std::to_string(s * o) +
                    " pairs, over the limit of " +
                    std::to_string(opt_.query_max_pairs) +
                    " (semapd --query-max-pairs); narrow the subject or "
                    "object");
  }

  // Answers one pair or nearest query on the replica; a bad request gets
  // ok=false with the message, never an exception out of the thread.
  // A history request, on the query thread: the store read through a
  // read-only connection of its own (WAL: the batch path goes on writing).
  void AnswerHistory(const QueryJob& job) {
    ++queries_;
    char* client_id = const_cast<char*>(job.client_id.c_str());
    std::vector<semap_QueryRow> rows;
    const uint64_t seq = replica_->seq();
    std::string error;
    try {
      if (store_path_.empty()) {
        throw Error(ErrorCode::kInvalidState, "QueryRequest.history",
                    "semapd runs without --store: it keeps no fact history");
      }
      if (!history_) history_.emplace(store::OpenForReading(store_path_));
      const store::HistoryQuery q =
          store::HistoryQueryFromJson(job.history, "QueryRequest.history");
      const std::optional<double> now = history_->last_time();
      std::string lines;
      for (const store::Interval& i : history_->History(q)) {
        lines += store::IntervalToJson(i, now) + "\n";
      }
      WriteReply(job.request_id, client_id, true, error, rows, seq, false, "",
                 lines);
      return;
    } catch (const Error& e) {
      error = e.info().ToString();
    } catch (const std::exception& e) {
      error = std::string("history query failed: ") + e.what();
    }
    QueryFailed(job.request_id, client_id, error, seq);
  }

  void AnswerQuery(const QueryJob& job) {
    if (!job.history.empty()) {
      AnswerHistory(job);
      return;
    }
    ++queries_;
    const World& world = replica_->world();
    const uint64_t seq = replica_->seq();
    char* client_id = const_cast<char*>(job.client_id.c_str());
    std::vector<std::string> names;  // keeps row strings alive
    std::vector<semap_QueryRow> rows;
    std::string error;
    try {
      const ParsedQuery parsed =
          ParseQueryOptions(world, job.options, OptionNames::kFields);
      std::vector<PairFact> facts;
      if (const auto* q = std::get_if<Query>(&parsed)) {
        CheckWork(world, *q);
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
      // `facts` must outlive the write (labels); write inside the scope.
      WriteReply(job.request_id, client_id, true, error, rows, seq);
      return;
    } catch (const Error& e) {
      error = e.info().ToString();
    } catch (const std::exception& e) {
      error = std::string("query failed: ") + e.what();
    }
    QueryFailed(job.request_id, client_id, error, seq);
  }

  void QueryFailed(uint64_t request_id, char* client_id,
                   const std::string& error, uint64_t seq) {
    ++query_errors_;
    opt_.log("QueryRequest " + std::to_string(request_id) + " from \"" +
             internal::Str(client_id) + "\" failed: " + error);
    std::vector<semap_QueryRow> rows;
    WriteReply(request_id, client_id, false, error, rows, seq);
  }

  void WriteReply(uint64_t request_id, char* client_id, bool ok,
                  const std::string& error, std::vector<semap_QueryRow>& rows,
                  uint64_t seq, bool holds = false,
                  const std::string& explanation = "",
                  const std::string& intervals = "") {
    semap_QueryReply r{};
    r.holds = holds;
    r.explanation = const_cast<char*>(explanation.c_str());
    r.intervals = const_cast<char*>(intervals.c_str());
    r.request_id = request_id;
    r.client_id = client_id;
    r.seq = seq;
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
      Expected<ChangeSet> r = ApplyBatch(merged);
      if (r) {
        c_.applied += pending.size();
        Applied(std::move(merged), r.value());
        return;
      }
      // Fall back to one batch per sample so only the bad ones are rejected.
    }
    for (Pending& p : pending) {
      Expected<ChangeSet> r = ApplyBatch(p.batch);
      if (!r) {
        Reject(p.what, r.errors());
        continue;
      }
      ++c_.applied;
      Applied(std::move(p.batch), r.value());
    }
  }

  // Applies a batch to the map; with a store, records it first (a batch the
  // store refuses changes nothing) and snapshots when one is due.
  Expected<ChangeSet> ApplyBatch(const UpdateBatch& batch) {
    if (!store_) return map_.Apply(batch);
    incremental::RecordedApply extra;
    Expected<ChangeSet> r =
        incremental::ApplyRecorded(map_, batch, *store_, base_, &extra);
    if (extra.checkpoint_error) opt_.log(extra.checkpoint_error->ToString());
    return r;
  }

  // Publishes an accepted batch's changes and hands the batch to the
  // replica of the query thread.
  void Applied(UpdateBatch b, const ChangeSet& cs) {
    ++c_.batches;
    if (TouchesInstances(b)) joint_index_.Rebuild(map_.engine().world());
    Publish(cs);
    if (viz_) viz_->Observe(map_.engine().world(), b, cs.changes);
    if (opt_.observe) opt_.observe(map_.engine().world(), &b, cs);
    bool wake = false;
    {
      std::lock_guard<std::mutex> lock(mu_);
      batches_.push_back({std::move(b), DerivedClassChanges(cs.changes)});
      wake = batches_.size() == kCatchUpBatches;
    }
    if (wake) cv_.notify_one();
  }

  void Reject(const std::string& what, const std::vector<ErrorInfo>& errors) {
    ++c_.rejected;
    last_error_ = what + " rejected: " + JoinErrors(errors);
    opt_.log(last_error_);
    status_dirty_ = true;
  }

  // Both threads write (dds_write is thread-safe).
  void Write(dds_entity_t w, const void* sample, const char* call) {
    const dds_return_t rc = dds_write(w, sample);
    if (rc < 0) {
      ++write_errors_;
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
          ++write_errors_;
          opt_.log(std::string("dds_dispose(RelationFact) failed: ") +
                   dds_strretcode(-rc));
        }
      } else {
        Write(w_facts_, &f, "dds_write(RelationFact)");
      }
    }
    status_dirty_ = true;
  }

  // The fact set alone (a reopened store's current facts, all `+`).
  void PublishFacts(const ChangeSet& cs) {
    for (ChangeLine line : cs.changes) {
      line.seq = cs.seq;
      const semap_RelationFact f = internal::ToFactSample(line);
      Write(w_facts_, &f, "dds_write(RelationFact)");
    }
    status_dirty_ = true;
  }

  // The rviz2 markers and the navigation map, when asked for: every spec
  // the markers draw must be one of the map's.
  void StartViz(const ChangeSet& initial) {
    if (!opt_.markers && !opt_.navmap) return;
    for (const std::string& spec : opt_.marker_specs) {
      if (map_.engine().FindSpec(spec) == nullptr) {
        throw Error(ErrorCode::kUnknownRelation, "--marker-spec",
                    "no relation spec named '" + spec + "'");
      }
    }
    internal::VizOptions v;
    v.markers = opt_.markers;
    v.marker_specs = opt_.marker_specs;
    v.navmap = opt_.navmap;
    v.map_period_ms = opt_.map_period_ms;
    v.period_ms = opt_.viz_period_ms;
    v.full_period_ms = opt_.markers_full_period_ms;
    v.log = opt_.log;
    viz_ = std::make_unique<internal::VizPublisher>(participant_.get(),
                                                    std::move(v));
    viz_->Start(map_.engine().world(), initial.changes);
  }

  void WriteStatus() {
    semap_Status s{};
    s.seq = map_.engine().seq();
    s.applied = c_.applied;
    s.rejected = c_.rejected;
    s.ignored = c_.ignored;
    s.last_error = const_cast<char*>(last_error_.c_str());
    s.samples = samples_.load();
    s.coalesced = coalesced_.load();
    Write(w_status_, &s, "dds_write(Status)");
    status_dirty_ = false;
  }

  DaemonOptions opt_;
  rules::SemanticMap map_;
  internal::JointIndex joint_index_;
  DaemonCounters c_;  // update loop only; the atomics below are shared
  std::atomic<uint64_t> queries_{0};
  std::atomic<uint64_t> query_errors_{0};
  std::atomic<uint64_t> write_errors_{0};
  std::mutex log_mu_;

  // The scene the map was built from, and the store that records its
  // batches (none without --store).
  SceneDescription base_;
  std::optional<store::Store> store_;
  std::string store_path_;  // for the query thread's own connection
  std::optional<store::Store> history_;  // query thread: read-only

  // The query thread: its replica (built on the thread from the map's state
  // at startup), and what the update loop hands it.
  incremental::Checkpoint replica_start_;
  std::optional<incremental::Engine> replica_;
  std::mutex mu_;
  std::condition_variable cv_;
  // Accepted, not yet in the replica, with their derived-class changes.
  std::deque<ReplicaBatch> batches_;
  std::vector<incremental::ClassChange> replica_classes_;  // at startup
  std::deque<QueryJob> jobs_;
  bool stop_queries_ = false;
  std::thread query_thread_;
  std::string last_error_;
  bool status_dirty_ = false;
  std::unique_ptr<internal::VizPublisher> viz_;  // null: no markers

  // The intake thread and its queue (IntakeLoop).
  std::thread intake_thread_;
  std::mutex intake_mu_;
  std::condition_variable intake_space_;
  std::deque<Intake> intake_;
  // (parent, child) -> (queue index, transform index) of its queued transform.
  std::unordered_map<std::string, std::pair<size_t, size_t>> intake_tf_;
  bool stop_intake_ = false;
  std::atomic<uint64_t> samples_{0};
  std::atomic<uint64_t> coalesced_{0};
  dds_time_t stamp_ = 0;  // source timestamp of the sample being converted

  // The participant is declared before its children, so they are deleted
  // first and it last.
  Entity participant_;
  Entity waitset_;
  Entity intake_waitset_;
  Entity intake_guard_;
  std::vector<Entity> topics_;
  std::vector<Entity> readers_;
  std::vector<Entity> writers_;
  dds_entity_t r_cmd_ = 0, r_pose_ = 0, r_joints_ = 0, r_gnss_ = 0;
  dds_entity_t r_batch_ = 0, r_ping_ = 0;
  dds_entity_t r_tf_ = 0, r_tfs_ = 0, r_js_ = 0, r_navsat_ = 0;
  dds_entity_t w_pong_ = 0, w_changes_ = 0, w_facts_ = 0, w_status_ = 0;
  dds_entity_t r_query_ = 0, w_reply_ = 0;
};

Daemon::Daemon(store::Opened opened, DaemonOptions options)
    : impl_(std::make_unique<Impl>(std::move(opened), std::move(options))) {}

Daemon::Daemon(const SceneDescription& scene, DaemonOptions options)
    : impl_(std::make_unique<Impl>(scene, std::move(options))) {}
Daemon::Daemon(Daemon&&) noexcept = default;
Daemon& Daemon::operator=(Daemon&&) noexcept = default;
Daemon::~Daemon() = default;

void Daemon::Run(const std::atomic<bool>& stop) { impl_->Run(stop); }
DaemonCounters Daemon::counters() const { return impl_->counters(); }

std::optional<maps::OccupancyGrid> Daemon::navmap_grid(size_t level) const {
  return impl_->navmap_grid(level);
}

}  // namespace semap::dds
