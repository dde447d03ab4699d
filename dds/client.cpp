// SPDX-License-Identifier: Apache-2.0
// Client-side publishers and subscribers of semapd's topics (client.h).
#include "dds/client.h"

#include <algorithm>
#include <chrono>
#include <thread>
#include <variant>

#include <unistd.h>

#include "core/common/pose.h"
#include "dds/convert_internal.h"
#include "dds/dds_internal.h"

namespace semap::dds {
namespace {

using internal::Check;
using internal::Entity;
using internal::Qos;

char* Borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }

void Write(dds_entity_t w, const void* sample, const char* call) {
  Check(dds_write(w, sample), call);
}

// Waits until writer w has >= n matched readers.
bool WaitPublicationMatched(dds_entity_t w, uint32_t n, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(timeout_ms);
  for (;;) {
    dds_publication_matched_status_t st{};
    Check(dds_get_publication_matched_status(w, &st),
          "dds_get_publication_matched_status");
    if (st.current_count >= n) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool WaitSubscriptionMatched(dds_entity_t r, uint32_t n, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(timeout_ms);
  for (;;) {
    dds_subscription_matched_status_t st{};
    Check(dds_get_subscription_matched_status(r, &st),
          "dds_get_subscription_matched_status");
    if (st.current_count >= n) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// A participant with a waitset and helpers to make entities.
struct Node {
  explicit Node(const Endpoint& endpoint) {
    participant = internal::CreateParticipant(endpoint);
    waitset = Entity(dds_create_waitset(participant.get()), "dds_create_waitset");
  }
  dds_entity_t Topic(const dds_topic_descriptor_t* d, const std::string& n) {
    children.push_back(internal::MakeTopic(participant.get(), d, n));
    return children.back().get();
  }
  dds_entity_t Writer(dds_entity_t t, const Qos& q) {
    children.push_back(Entity(
        dds_create_writer(participant.get(), t, q.get(), nullptr),
        "dds_create_writer"));
    return children.back().get();
  }
  dds_entity_t Reader(dds_entity_t t, const Qos& q) {
    children.push_back(Entity(
        dds_create_reader(participant.get(), t, q.get(), nullptr),
        "dds_create_reader"));
    const dds_entity_t r = children.back().get();
    const dds_entity_t c = Check(dds_create_readcondition(r, DDS_ANY_STATE),
                                 "dds_create_readcondition");
    Check(dds_waitset_attach(waitset.get(), c, r), "dds_waitset_attach");
    return r;
  }
  // Waits for data on any attached reader, up to timeout_us.
  void Wait(int64_t timeout_us) {
    Check(dds_waitset_wait(waitset.get(), nullptr, 0, DDS_USECS(timeout_us)),
          "dds_waitset_wait");
  }
  ~Node() {
    // Children first, then the participant.
    while (!children.empty()) children.pop_back();
  }

  Entity participant;
  Entity waitset;
  std::vector<Entity> children;
};

// Takes all samples of reader r, calling f(sample, info) for each.
template <class T, class F>
int TakeAll(dds_entity_t r, F&& f) {
  constexpr int kChunk = 64;
  void* samples[kChunk];
  dds_sample_info_t infos[kChunk];
  int total = 0;
  for (;;) {
    std::fill(std::begin(samples), std::end(samples), nullptr);
    const dds_return_t n =
        Check(dds_take(r, samples, infos, kChunk, kChunk), "dds_take");
    for (int i = 0; i < n; ++i) {
      f(*static_cast<const T*>(samples[i]), infos[i]);
    }
    if (n > 0) dds_return_loan(r, samples, n);
    total += n;
    if (n < kChunk) return total;
  }
}

std::array<double, 4> QuatOf(const incremental::PoseValue& p) {
  if (p.quat) return *p.quat;
  if (p.rpy) {
    const Eigen::Quaterniond q(
        RotationFromRpy((*p.rpy)[0], (*p.rpy)[1], (*p.rpy)[2]));
    return {q.x(), q.y(), q.z(), q.w()};
  }
  return {0, 0, 0, 1};
}

}  // namespace

int64_t MonotonicNanoseconds() { return internal::MonotonicNs(); }

// --- UpdatePublisher -------------------------------------------------------

class UpdatePublisher::Impl {
 public:
  explicit Impl(const Endpoint& ep) : node(ep) {
    Qos q;
    internal::SetReliableKeepAll(q);
    pose = node.Writer(node.Topic(&semap_PoseUpdate_desc, ep.pose_topic()), q);
    joints =
        node.Writer(node.Topic(&semap_JointUpdate_desc, ep.joints_topic()), q);
    command = node.Writer(
        node.Topic(&semap_ObjectCommand_desc, ep.command_topic()), q);
    gnss = node.Writer(node.Topic(&semap_GnssFix_desc, ep.gnss_topic()), q);
    batch = node.Writer(node.Topic(&semap_Batch_desc, ep.batch_topic()), q);
  }
  Node node;
  dds_entity_t pose = 0, joints = 0, command = 0, gnss = 0, batch = 0;
};

UpdatePublisher::UpdatePublisher(const Endpoint& endpoint)
    : impl_(std::make_unique<Impl>(endpoint)) {}
UpdatePublisher::UpdatePublisher(UpdatePublisher&&) noexcept = default;
UpdatePublisher& UpdatePublisher::operator=(UpdatePublisher&&) noexcept =
    default;
UpdatePublisher::~UpdatePublisher() = default;

bool UpdatePublisher::WaitForDaemon(int timeout_ms) {
  return WaitPublicationMatched(impl_->pose, 1, timeout_ms) &&
         WaitPublicationMatched(impl_->joints, 1, timeout_ms) &&
         WaitPublicationMatched(impl_->command, 1, timeout_ms) &&
         WaitPublicationMatched(impl_->gnss, 1, timeout_ms) &&
         WaitPublicationMatched(impl_->batch, 1, timeout_ms);
}


void UpdatePublisher::PublishPose(const std::string& frame,
                                  const std::array<double, 3>& xyz,
                                  const std::array<double, 4>& q) {
  semap_PoseUpdate s{};
  s.frame = Borrow(frame);
  std::copy(xyz.begin(), xyz.end(), s.position);
  std::copy(q.begin(), q.end(), s.orientation);
  s.stamp = internal::MonotonicNs();
  Write(impl_->pose, &s, "dds_write(PoseUpdate)");
}

namespace {

// The samples of one batch, borrowing the batch's strings (dds_write
// copies): each update becomes an element of its kind, in `order`.
struct BatchSamples {
  std::vector<semap_ObjectCommand> commands;
  std::vector<semap_PoseUpdate> poses;
  std::vector<semap_JointUpdate> joints;
  std::vector<semap_GnssFix> fixes;
  std::string order;
  // The joint names and values each JointUpdate points into.
  std::vector<std::vector<char*>> joint_names;
  std::vector<std::vector<double>> joint_values;
  bool has_command = false;
};

semap_PoseUpdate PoseSample(const incremental::PoseUpdate& p) {
  semap_PoseUpdate s{};
  s.frame = Borrow(p.frame);
  std::copy(p.pose.xyz.begin(), p.pose.xyz.end(), s.position);
  const auto q = QuatOf(p.pose);
  std::copy(q.begin(), q.end(), s.orientation);
  s.stamp = internal::MonotonicNs();
  return s;
}

semap_GnssFix GnssSample(const std::string& frame, const GnssFix& fix) {
  semap_GnssFix s{};
  s.frame = Borrow(frame);
  s.latitude = fix.lat;
  s.longitude = fix.lon;
  s.altitude = fix.alt;
  s.has_heading = fix.heading.has_value();
  s.heading = fix.heading.value_or(0.0);
  s.stamp = internal::MonotonicNs();
  return s;
}

// A JointUpdate pointing into the names and values appended to `out`.
void AddJointSample(const incremental::JointsUpdate& j, BatchSamples& out) {
  std::vector<char*>& names = out.joint_names.emplace_back();
  std::vector<double>& values = out.joint_values.emplace_back();
  for (const auto& [name, v] : j.positions) {
    names.push_back(Borrow(name));
    values.push_back(v);
  }
  semap_JointUpdate s{};
  s.instance = Borrow(j.instance);
  s.names._length = s.names._maximum = static_cast<uint32_t>(names.size());
  s.names._buffer = names.data();
  s.positions._length = s.positions._maximum =
      static_cast<uint32_t>(values.size());
  s.positions._buffer = values.data();
  s.stamp = internal::MonotonicNs();
  out.joints.push_back(s);
}

// An add / remove / reparent as an ObjectCommand.
// @throws Error kUnsupported for what the topic cannot carry.
semap_ObjectCommand CommandSample(const incremental::Update& u) {
  static const std::string kEmpty;
  static const std::string kAdd = "add", kRemove = "remove",
                           kReparent = "reparent";
  semap_ObjectCommand s{};
  s.orientation[3] = 1.0;
  s.model = s.parent = Borrow(kEmpty);
  if (const auto* a = std::get_if<incremental::AddUpdate>(&u.op)) {
    if (!a->joints.empty()) {
      throw Error(ErrorCode::kUnsupported, "ObjectCommand",
                  "add with joint positions (send a JointUpdate after)");
    }
    s.op = Borrow(kAdd);
    s.name = Borrow(a->name);
    s.model = Borrow(a->model);
    s.parent = Borrow(a->parent);
    std::copy(a->pose.xyz.begin(), a->pose.xyz.end(), s.position);
    const auto q = QuatOf(a->pose);
    std::copy(q.begin(), q.end(), s.orientation);
  } else if (const auto* r = std::get_if<incremental::RemoveUpdate>(&u.op)) {
    s.op = Borrow(kRemove);
    s.name = Borrow(r->name);
  } else if (const auto* rp = std::get_if<incremental::ReparentUpdate>(&u.op)) {
    if (rp->keep != KeepPose::kWorld) {
      throw Error(ErrorCode::kUnsupported, "ObjectCommand",
                  "reparent keeps the world pose only");
    }
    s.op = Borrow(kReparent);
    s.name = Borrow(rp->frame);
    s.parent = Borrow(rp->parent);
  } else {
    throw Error(ErrorCode::kUnsupported, "UpdatePublisher",
                "relation updates have no DDS topic yet");
  }
  return s;
}

BatchSamples SamplesOf(const incremental::UpdateBatch& batch) {
  BatchSamples out;
  // Pointers into these stay valid: no reallocation after this.
  out.joint_names.reserve(batch.updates.size());
  out.joint_values.reserve(batch.updates.size());
  for (const incremental::Update& u : batch.updates) {
    if (const auto* p = std::get_if<incremental::PoseUpdate>(&u.op)) {
      out.poses.push_back(PoseSample(*p));
      out.order += 'p';
    } else if (const auto* g = std::get_if<incremental::GnssUpdate>(&u.op)) {
      out.fixes.push_back(GnssSample(g->frame, g->fix));
      out.order += 'g';
    } else if (const auto* j = std::get_if<incremental::JointsUpdate>(&u.op)) {
      AddJointSample(*j, out);
      out.order += 'j';
    } else {
      out.commands.push_back(CommandSample(u));
      out.order += 'c';
      out.has_command = true;
    }
  }
  return out;
}

template <typename Seq, typename T>
void Point(Seq& seq, std::vector<T>& v) {
  seq._length = seq._maximum = static_cast<uint32_t>(v.size());
  seq._buffer = v.data();
}

}  // namespace

void UpdatePublisher::PublishGnss(const std::string& frame, const GnssFix& fix) {
  const semap_GnssFix s = GnssSample(frame, fix);
  Write(impl_->gnss, &s, "dds_write(GnssFix)");
}

void UpdatePublisher::Publish(const incremental::UpdateBatch& batch) {
  BatchSamples samples = SamplesOf(batch);
  dds_entity_t acked = 0;
  if (samples.order.size() > 1) {
    semap_Batch s{};
    Point(s.commands, samples.commands);
    Point(s.poses, samples.poses);
    Point(s.joints, samples.joints);
    Point(s.fixes, samples.fixes);
    s.order = Borrow(samples.order);
    s.stamp = internal::MonotonicNs();
    Write(impl_->batch, &s, "dds_write(Batch)");
    if (samples.has_command) acked = impl_->batch;
  } else if (!samples.poses.empty()) {
    Write(impl_->pose, &samples.poses[0], "dds_write(PoseUpdate)");
  } else if (!samples.fixes.empty()) {
    Write(impl_->gnss, &samples.fixes[0], "dds_write(GnssFix)");
  } else if (!samples.joints.empty()) {
    Write(impl_->joints, &samples.joints[0], "dds_write(JointUpdate)");
  } else if (!samples.commands.empty()) {
    Write(impl_->command, &samples.commands[0], "dds_write(ObjectCommand)");
    acked = impl_->command;
  }
  if (acked != 0) {
    // Topics are not ordered among each other. Once the daemon's reader
    // acknowledged the command, it takes it before any later pose or joint
    // sample (semapd takes commands and batches first on every wake).
    const dds_return_t rc = dds_wait_for_acks(acked, DDS_SECS(5));
    if (rc != DDS_RETCODE_TIMEOUT) Check(rc, "dds_wait_for_acks");
  }
}

bool UpdatePublisher::WaitForAcks(int timeout_ms) {
  for (dds_entity_t w :
       {impl_->pose, impl_->joints, impl_->command, impl_->gnss, impl_->batch}) {
    const dds_return_t rc = dds_wait_for_acks(w, DDS_MSECS(timeout_ms));
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    Check(rc, "dds_wait_for_acks");
  }
  return true;
}

// --- ChangeSubscriber ------------------------------------------------------

class ChangeSubscriber::Impl {
 public:
  explicit Impl(const Endpoint& ep) : node(ep) {
    Qos q;
    internal::SetReliableKeepAll(q);
    changes = node.Reader(
        node.Topic(&semap_RelationChange_desc, ep.changes_topic()), q);
    Qos s;
    internal::SetTransientLocal(s, 1);
    status = node.Reader(node.Topic(&semap_Status_desc, ep.status_topic()), s);
  }
  void Drain(std::vector<ChangeLine>* out) {
    TakeAll<semap_RelationChange>(
        changes, [&](const semap_RelationChange& c, const dds_sample_info_t& i) {
          if (i.valid_data) out->push_back(internal::FromSample(c));
        });
    TakeAll<semap_Status>(
        status, [&](const semap_Status& s, const dds_sample_info_t& i) {
          if (!i.valid_data) return;
          last = DaemonStatus{s.seq, s.applied, s.rejected, s.ignored,
                              internal::Str(s.last_error)};
        });
  }
  Node node;
  dds_entity_t changes = 0, status = 0;
  std::optional<DaemonStatus> last;
};

ChangeSubscriber::ChangeSubscriber(const Endpoint& endpoint)
    : impl_(std::make_unique<Impl>(endpoint)) {}
ChangeSubscriber::ChangeSubscriber(ChangeSubscriber&&) noexcept = default;
ChangeSubscriber& ChangeSubscriber::operator=(ChangeSubscriber&&) noexcept =
    default;
ChangeSubscriber::~ChangeSubscriber() = default;

bool ChangeSubscriber::WaitForDaemon(int timeout_ms) {
  return WaitSubscriptionMatched(impl_->changes, 1, timeout_ms);
}

std::vector<ChangeLine> ChangeSubscriber::Take(int64_t timeout_us) {
  std::vector<ChangeLine> out;
  impl_->Drain(&out);
  if (out.empty() && timeout_us > 0) {
    impl_->node.Wait(timeout_us);
    impl_->Drain(&out);
  }
  return out;
}

std::optional<DaemonStatus> ChangeSubscriber::Status() {
  TakeAll<semap_Status>(
      impl_->status, [&](const semap_Status& s, const dds_sample_info_t& i) {
        if (!i.valid_data) return;
        impl_->last = DaemonStatus{s.seq, s.applied, s.rejected, s.ignored,
                                   internal::Str(s.last_error)};
      });
  return impl_->last;
}

// --- FactSubscriber --------------------------------------------------------

class FactSubscriber::Impl {
 public:
  explicit Impl(const Endpoint& ep) : node(ep) {
    Qos q;
    internal::SetTransientLocal(q, 1);
    facts =
        node.Reader(node.Topic(&semap_RelationFact_desc, ep.facts_topic()), q);
  }
  int Drain() {
    return TakeAll<semap_RelationFact>(
        facts, [&](const semap_RelationFact& f, const dds_sample_info_t& i) {
          ChangeLine l = internal::FromFactSample(f);
          Key k{l.rel, l.subject, l.object};
          if (i.valid_data && i.instance_state == DDS_IST_ALIVE) {
            current[k] = std::move(l);
          } else if (i.instance_state != DDS_IST_ALIVE) {
            current.erase(k);
          }
        });
  }
  Node node;
  dds_entity_t facts = 0;
  std::map<Key, ChangeLine> current;
};

FactSubscriber::FactSubscriber(const Endpoint& endpoint)
    : impl_(std::make_unique<Impl>(endpoint)) {}
FactSubscriber::FactSubscriber(FactSubscriber&&) noexcept = default;
FactSubscriber& FactSubscriber::operator=(FactSubscriber&&) noexcept = default;
FactSubscriber::~FactSubscriber() = default;

int FactSubscriber::Update(int64_t timeout_us) {
  int n = impl_->Drain();
  if (n == 0 && timeout_us > 0) {
    impl_->node.Wait(timeout_us);
    n = impl_->Drain();
  }
  return n;
}

const std::map<FactSubscriber::Key, ChangeLine>& FactSubscriber::facts()
    const {
  return impl_->current;
}

// --- QueryClient -----------------------------------------------------------

class QueryClient::Impl {
 public:
  Impl(const Endpoint& ep, std::string id) : node(ep), client_id(std::move(id)) {
    if (client_id.empty()) {
      client_id = "client-" + std::to_string(::getpid()) + "-" +
                  std::to_string(reinterpret_cast<uintptr_t>(this)) + "-" +
                  std::to_string(internal::MonotonicNs());
    }
    Qos q;
    internal::SetReliableKeepAll(q);
    request = node.Writer(
        node.Topic(&semap_QueryRequest_desc, ep.query_request_topic()), q);
    Qos r;
    internal::SetTransientLocal(r, 1);
    reply = node.Reader(
        node.Topic(&semap_QueryReply_desc, ep.query_reply_topic()), r);
  }
  Node node;
  std::string client_id;
  dds_entity_t request = 0, reply = 0;
  uint64_t next_id = 1;
};

QueryClient::QueryClient(const Endpoint& endpoint, std::string client_id)
    : impl_(std::make_unique<Impl>(endpoint, std::move(client_id))) {}
QueryClient::QueryClient(QueryClient&&) noexcept = default;
QueryClient& QueryClient::operator=(QueryClient&&) noexcept = default;
QueryClient::~QueryClient() = default;

const std::string& QueryClient::client_id() const { return impl_->client_id; }

bool QueryClient::WaitForDaemon(int timeout_ms) {
  return WaitPublicationMatched(impl_->request, 1, timeout_ms) &&
         WaitSubscriptionMatched(impl_->reply, 1, timeout_ms);
}

std::optional<QueryAnswer> QueryClient::Ask(const QueryOptions& q,
                                            int timeout_ms) {
  return Send(q, "", timeout_ms);
}

std::optional<QueryAnswer> QueryClient::Why(const std::string& fact,
                                            int timeout_ms) {
  return Send(QueryOptions{}, fact, timeout_ms);
}

std::optional<QueryAnswer> QueryClient::History(const std::string& filter,
                                                int timeout_ms) {
  return Send(QueryOptions{}, "", timeout_ms, filter);
}

std::optional<QueryAnswer> QueryClient::Send(const QueryOptions& q,
                                             const std::string& why,
                                             int timeout_ms,
                                             const std::string& history) {
  const uint64_t id = impl_->next_id++;
  semap_QueryRequest s = internal::ToSample(q);
  s.request_id = id;
  s.client_id = Borrow(impl_->client_id);
  s.why = Borrow(why);
  s.history = Borrow(history);
  Write(impl_->request, &s, "dds_write(QueryRequest)");

  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(timeout_ms);
  std::optional<QueryAnswer> answer;
  for (;;) {
    TakeAll<semap_QueryReply>(
        impl_->reply, [&](const semap_QueryReply& r, const dds_sample_info_t& i) {
          if (!i.valid_data || r.request_id != id ||
              internal::Str(r.client_id) != impl_->client_id) {
            return;  // another client's, or an older reply of ours
          }
          QueryAnswer a;
          a.ok = r.ok;
          a.error = internal::Str(r.error);
          a.holds = r.holds;
          a.explanation = internal::Str(r.explanation);
          a.intervals = internal::Str(r.intervals);
          a.seq = r.seq;
          for (uint32_t k = 0; k < r.rows._length; ++k) {
            const semap_QueryRow& row = r.rows._buffer[k];
            QueryRowValue v;
            v.subject = internal::Str(row.subject);
            v.object = internal::Str(row.object);
            if (row.has_value) v.value = row.value;
            v.label = internal::Str(row.label);
            a.rows.push_back(std::move(v));
          }
          answer = std::move(a);
        });
    if (answer) return answer;
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds(0)) return std::nullopt;
    impl_->node.Wait(std::min<int64_t>(
        20000, std::chrono::duration_cast<std::chrono::microseconds>(left).count() + 1));
  }
}

// --- RosPublisher ----------------------------------------------------------

class RosPublisher::Impl {
 public:
  explicit Impl(const Endpoint& ep) : node(ep) {
    // The rmw disables autodispose (writer_data_lifecycle false).
    Qos tfq;
    dds_qset_reliability(tfq.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(tfq.get(), DDS_HISTORY_KEEP_LAST, 100);
    dds_qset_writer_data_lifecycle(tfq.get(), false);
    tf = node.Writer(
        node.Topic(&tf2_msgs_msg_dds__TFMessage__desc, kRosTfTopic), tfq);
    Qos sq;
    internal::SetTransientLocal(sq, 1);
    dds_qset_writer_data_lifecycle(sq.get(), false);
    tf_static = node.Writer(
        node.Topic(&tf2_msgs_msg_dds__TFMessage__desc, kRosTfStaticTopic), sq);
    Qos jq;
    dds_qset_reliability(jq.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(jq.get(), DDS_HISTORY_KEEP_LAST, 10);
    dds_qset_writer_data_lifecycle(jq.get(), false);
    joints = node.Writer(node.Topic(&sensor_msgs_msg_dds__JointState__desc,
                                    kRosJointStatesTopic),
                         jq);
    navsat = node.Writer(node.Topic(&sensor_msgs_msg_dds__NavSatFix__desc,
                                    std::string("rt/") + kRosNavSatFixName),
                         jq);
  }
  Node node;
  dds_entity_t tf = 0, tf_static = 0, joints = 0, navsat = 0;
};

RosPublisher::RosPublisher(const Endpoint& endpoint)
    : impl_(std::make_unique<Impl>(endpoint)) {}
RosPublisher::RosPublisher(RosPublisher&&) noexcept = default;
RosPublisher& RosPublisher::operator=(RosPublisher&&) noexcept = default;
RosPublisher::~RosPublisher() = default;

bool RosPublisher::WaitForSubscribers(int timeout_ms) {
  return WaitPublicationMatched(impl_->tf, 1, timeout_ms) &&
         WaitPublicationMatched(impl_->tf_static, 1, timeout_ms) &&
         WaitPublicationMatched(impl_->joints, 1, timeout_ms);
}

void RosPublisher::PublishTf(const std::vector<RosTransform>& transforms,
                             bool is_static) {
  const builtin_interfaces_msg_dds__Time_ now = internal::RosNow();
  std::vector<geometry_msgs_msg_dds__TransformStamped_> ts(transforms.size());
  for (size_t i = 0; i < transforms.size(); ++i) {
    const RosTransform& t = transforms[i];
    auto& m = ts[i];
    m.header_.stamp_ = now;
    m.header_.frame_id_ = Borrow(t.parent);
    m.child_frame_id_ = Borrow(t.child);
    m.transform_.translation_ = {t.xyz[0], t.xyz[1], t.xyz[2]};
    m.transform_.rotation_ = {t.quat_xyzw[0], t.quat_xyzw[1], t.quat_xyzw[2],
                              t.quat_xyzw[3]};
  }
  tf2_msgs_msg_dds__TFMessage_ msg{};
  msg.transforms_._length = msg.transforms_._maximum =
      static_cast<uint32_t>(ts.size());
  msg.transforms_._buffer = ts.data();
  Write(is_static ? impl_->tf_static : impl_->tf, &msg,
        "dds_write(TFMessage)");
}

bool RosPublisher::WaitForNavSatSubscribers(int timeout_ms, int count) {
  return WaitPublicationMatched(impl_->navsat, count, timeout_ms);
}

void RosPublisher::PublishNavSatFix(const std::string& frame, double lat,
                                    double lon, double alt, int status) {
  sensor_msgs_msg_dds__NavSatFix_ m{};
  m.header_.stamp_ = internal::RosNow();
  m.header_.frame_id_ = Borrow(frame);
  m.status_.status_ = static_cast<int8_t>(status);
  m.status_.service_ = 1;  // SERVICE_GPS
  m.latitude_ = lat;
  m.longitude_ = lon;
  m.altitude_ = alt;
  m.position_covariance_type_ = 0;  // COVARIANCE_TYPE_UNKNOWN
  Write(impl_->navsat, &m, "dds_write(NavSatFix)");
}

void RosPublisher::PublishJointState(const std::vector<std::string>& names,
                                     const std::vector<double>& positions) {
  std::vector<char*> n;
  for (const std::string& s : names) n.push_back(Borrow(s));
  std::vector<double> p = positions;
  static const std::string kEmpty;
  sensor_msgs_msg_dds__JointState_ m{};
  m.header_.frame_id_ = Borrow(kEmpty);
  m.name_._length = m.name_._maximum = static_cast<uint32_t>(n.size());
  m.name_._buffer = n.data();
  m.position_._length = m.position_._maximum = static_cast<uint32_t>(p.size());
  m.position_._buffer = p.data();
  Write(impl_->joints, &m, "dds_write(JointState)");
}

bool RosPublisher::WaitForAcks(int timeout_ms) {
  for (dds_entity_t w :
       {impl_->tf, impl_->tf_static, impl_->joints, impl_->navsat}) {
    const dds_return_t rc = dds_wait_for_acks(w, DDS_MSECS(timeout_ms));
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    Check(rc, "dds_wait_for_acks");
  }
  return true;
}

// --- Pinger ----------------------------------------------------------------

class Pinger::Impl {
 public:
  explicit Impl(const Endpoint& ep) : node(ep) {
    Qos q;
    internal::SetReliableKeepAll(q);
    ping = node.Writer(node.Topic(&semap_PoseUpdate_desc, ep.ping_topic()), q);
    pong = node.Reader(node.Topic(&semap_PoseUpdate_desc, ep.pong_topic()), q);
  }
  Node node;
  dds_entity_t ping = 0, pong = 0;
  std::string frame = "mug_fig11";  // same size as a real pose sample
  int64_t counter = 0;
};

Pinger::Pinger(const Endpoint& endpoint)
    : impl_(std::make_unique<Impl>(endpoint)) {}
Pinger::Pinger(Pinger&&) noexcept = default;
Pinger& Pinger::operator=(Pinger&&) noexcept = default;
Pinger::~Pinger() = default;

bool Pinger::WaitForDaemon(int timeout_ms) {
  return WaitPublicationMatched(impl_->ping, 1, timeout_ms) &&
         WaitSubscriptionMatched(impl_->pong, 1, timeout_ms);
}

std::optional<double> Pinger::RoundTrip(int64_t timeout_us) {
  semap_PoseUpdate s{};
  s.frame = Borrow(impl_->frame);
  s.orientation[3] = 1.0;
  const int64_t id = ++impl_->counter;
  s.stamp = id;
  const int64_t t0 = internal::MonotonicNs();
  Write(impl_->ping, &s, "dds_write(ping)");
  const int64_t deadline = t0 + timeout_us * 1000;
  for (;;) {
    bool got = false;
    TakeAll<semap_PoseUpdate>(
        impl_->pong, [&](const semap_PoseUpdate& r, const dds_sample_info_t& i) {
          if (i.valid_data && r.stamp == id) got = true;
        });
    const int64_t now = internal::MonotonicNs();
    if (got) return (now - t0) / 1e3;
    if (now >= deadline) return std::nullopt;
    impl_->node.Wait((deadline - now) / 1000 + 1);
  }
}

}  // namespace semap::dds
