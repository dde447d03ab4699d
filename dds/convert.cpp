// SPDX-License-Identifier: Apache-2.0
// Sample <-> semap value conversions at the edge of dds/ (see
// convert_internal.h), including the ROS 2 frame and joint name mapping.
#include "dds/convert_internal.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "dds/dds_internal.h"

namespace semap::dds::internal {
namespace {

using incremental::AddUpdate;
using incremental::JointsUpdate;
using incremental::PoseValue;
using incremental::RemoveUpdate;
using incremental::ReparentUpdate;
using incremental::Update;
using incremental::UpdateBatch;

PoseValue MakePose(const double p[3], const double q[4]) {
  PoseValue v;
  v.xyz = {p[0], p[1], p[2]};
  v.quat = std::array<double, 4>{q[0], q[1], q[2], q[3]};
  return v;
}

char* Borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }

}  // namespace

int64_t MonotonicNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1000000000 + ts.tv_nsec;
}

Expected<UpdateBatch> ToBatch(const semap_PoseUpdate& s) {
  UpdateBatch b;
  b.Pose(Str(s.frame), MakePose(s.position, s.orientation));
  return b;
}

Expected<UpdateBatch> ToBatch(const semap_GnssFix& s) {
  GnssFix fix;
  fix.lat = s.latitude;
  fix.lon = s.longitude;
  fix.alt = s.altitude;
  fix.heading.reset();
  if (s.has_heading) fix.heading = s.heading;
  UpdateBatch b;
  b.Gnss(Str(s.frame), fix);
  return b;
}

Expected<UpdateBatch> ToBatch(const semap_JointUpdate& s) {
  const std::string inst = Str(s.instance);
  if (s.names._length != s.positions._length) {
    return ErrorInfo{ErrorCode::kBadValue, "JointUpdate \"" + inst + "\"",
                     std::to_string(s.names._length) + " names but " +
                         std::to_string(s.positions._length) + " positions"};
  }
  JointValues q;
  for (uint32_t i = 0; i < s.names._length; ++i) {
    q[Str(s.names._buffer[i])] = s.positions._buffer[i];
  }
  UpdateBatch b;
  b.Joints(inst, q);
  return b;
}

Expected<UpdateBatch> ToBatch(const semap_ObjectCommand& s) {
  const std::string op = Str(s.op), name = Str(s.name);
  UpdateBatch b;
  if (op == "add") {
    AddUpdate a;
    a.name = name;
    a.model = Str(s.model);
    if (s.parent && *s.parent) a.parent = s.parent;
    a.pose = MakePose(s.position, s.orientation);
    b.updates.push_back(Update{a, 0, std::nullopt});
  } else if (op == "remove") {
    b.Remove(name);
  } else if (op == "reparent") {
    b.Reparent(name, Str(s.parent));
  } else {
    return ErrorInfo{ErrorCode::kBadValue, "ObjectCommand \"" + name + "\"",
                     "op \"" + op +
                         "\" is not one of \"add\", \"remove\", \"reparent\""};
  }
  return b;
}

namespace {

// Appends the one update of `one` (a converted element of a Batch) to `b`,
// or returns its error located in the batch.
Expected<void> Append(const Expected<UpdateBatch>& one, size_t index,
                      UpdateBatch& b) {
  if (!one) {
    ErrorInfo e = one.errors().front();
    e.location = "Batch update " + std::to_string(index + 1) + ", " + e.location;
    return e;
  }
  for (const Update& u : one->updates) b.updates.push_back(u);
  return {};
}

}  // namespace

Expected<UpdateBatch> ToBatch(const semap_Batch& s) {
  const std::string order = Str(s.order);
  size_t next_c = 0, next_p = 0, next_j = 0, next_g = 0;
  UpdateBatch b;
  auto bad = [&](const std::string& why) {
    return ErrorInfo{ErrorCode::kBadValue, "Batch", "order \"" + order + "\": " + why};
  };
  for (size_t i = 0; i < order.size(); ++i) {
    Expected<UpdateBatch> one = UpdateBatch{};
    const char k = order[i];
    if (k == 'c' && next_c < s.commands._length) {
      one = ToBatch(s.commands._buffer[next_c++]);
    } else if (k == 'p' && next_p < s.poses._length) {
      one = ToBatch(s.poses._buffer[next_p++]);
    } else if (k == 'j' && next_j < s.joints._length) {
      one = ToBatch(s.joints._buffer[next_j++]);
    } else if (k == 'g' && next_g < s.fixes._length) {
      one = ToBatch(s.fixes._buffer[next_g++]);
    } else if (k == 'c' || k == 'p' || k == 'j' || k == 'g') {
      return bad("letter " + std::to_string(i + 1) + " '" + std::string(1, k) +
                 "' has no element left");
    } else {
      return bad("letter " + std::to_string(i + 1) +
                 " is not one of 'c', 'p', 'j', 'g'");
    }
    if (auto r = Append(one, i, b); !r) return r.errors().front();
  }
  if (next_c != s.commands._length || next_p != s.poses._length ||
      next_j != s.joints._length || next_g != s.fixes._length) {
    return bad("names " + std::to_string(order.size()) + " updates but " +
               std::to_string(s.commands._length + s.poses._length +
                              s.joints._length + s.fixes._length) +
               " are sent");
  }
  if (b.updates.empty()) return bad("an empty batch");
  return b;
}

builtin_interfaces_msg_dds__Time_ RosNow() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return {static_cast<int32_t>(ns / 1000000000),
          static_cast<uint32_t>(ns % 1000000000)};
}

std::string RosFrameName(const char* frame_id) {
  std::string s = Str(frame_id);
  if (!s.empty() && s[0] == '/') s.erase(0, 1);
  return s;
}

NavSatFixValues DecodeNavSatFix(const sensor_msgs_msg_dds__NavSatFix_& m) {
  NavSatFixValues v;
  v.frame = RosFrameName(m.header_.frame_id_);
  v.fix.lat = m.latitude_;
  v.fix.lon = m.longitude_;
  v.fix.alt = m.altitude_;
  v.fix.heading.reset();
  v.status = m.status_.status_;
  return v;
}

UpdateBatch NavSatFixToBatch(const NavSatFixValues& m, const World& world,
                             uint64_t* ignored) {
  UpdateBatch b;
  if (m.status < 0 || !world.frame_tree().Find(m.frame)) {
    ++*ignored;
    return b;
  }
  GnssFix fix = m.fix;
  if (std::isnan(fix.alt) && world.geodetic_origin()) {
    fix.alt = world.geodetic_origin()->alt;
  }
  b.Gnss(m.frame, fix);
  return b;
}

std::vector<TfTransform> DecodeTf(const tf2_msgs_msg_dds__TFMessage_& m) {
  std::vector<TfTransform> out;
  out.reserve(m.transforms_._length);
  for (uint32_t i = 0; i < m.transforms_._length; ++i) {
    const auto& t = m.transforms_._buffer[i];
    const auto& tr = t.transform_.translation_;
    const auto& r = t.transform_.rotation_;
    const double p[3] = {tr.x_, tr.y_, tr.z_};
    const double q[4] = {r.x_, r.y_, r.z_, r.w_};
    out.push_back(TfTransform{RosFrameName(t.header_.frame_id_),
                              RosFrameName(t.child_frame_id_), MakePose(p, q)});
  }
  return out;
}

UpdateBatch TfToBatch(const std::vector<TfTransform>& transforms,
                      const World& world, uint64_t* ignored) {
  UpdateBatch b;
  const FrameTree& tree = world.frame_tree();
  for (const TfTransform& t : transforms) {
    std::optional<FrameId> f = tree.Find(t.child);
    if (!f || tree.is_root(*f) || tree.name(tree.parent(*f)) != t.parent) {
      ++*ignored;
      continue;
    }
    b.Pose(t.child, t.pose);
  }
  return b;
}

UpdateBatch TfToBatch(const tf2_msgs_msg_dds__TFMessage_& m,
                      const World& world, uint64_t* ignored) {
  return TfToBatch(DecodeTf(m), world, ignored);
}

JointStateValues DecodeJointState(const sensor_msgs_msg_dds__JointState_& m) {
  JointStateValues v;
  for (uint32_t i = 0; i < m.name_._length; ++i) {
    v.names.push_back(Str(m.name_._buffer[i]));
  }
  v.positions.assign(m.position_._buffer,
                     m.position_._buffer + m.position_._length);
  return v;
}

void JointIndex::Rebuild(const World& world) {
  bare_.clear();
  for (InstanceId id : world.instances()) {
    const Instance& inst = world.instance(id);
    const Model& model = world.model(inst.model());
    for (const Joint& j : model.joints) {
      if (!j.is_movable()) continue;
      auto [it, inserted] = bare_.emplace(j.name, inst.name());
      if (!inserted && it->second != inst.name()) it->second.clear();
    }
  }
}

Expected<UpdateBatch> JointIndex::ToBatch(
    const sensor_msgs_msg_dds__JointState_& m, const World& world,
    uint64_t* ignored) const {
  return ToBatch(DecodeJointState(m), world, ignored);
}

Expected<UpdateBatch> JointIndex::ToBatch(const JointStateValues& m,
                                          const World& world,
                                          uint64_t* ignored) const {
  if (m.positions.size() != m.names.size()) {
    return ErrorInfo{ErrorCode::kBadValue, "JointState",
                     std::to_string(m.names.size()) + " names but " +
                         std::to_string(m.positions.size()) + " positions"};
  }
  std::vector<std::pair<std::string, JointValues>> groups;
  for (size_t i = 0; i < m.names.size(); ++i) {
    const std::string& full = m.names[i];
    std::string inst, joint;
    const size_t slash = full.rfind('/');
    if (slash != std::string::npos) {
      inst = full.substr(0, slash);
      joint = full.substr(slash + 1);
      if (!world.FindInstance(inst)) inst.clear();
    } else {
      auto it = bare_.find(full);
      if (it != bare_.end()) inst = it->second;
      joint = full;
    }
    if (inst.empty()) {
      ++*ignored;
      continue;
    }
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const auto& e) { return e.first == inst; });
    if (g == groups.end()) {
      groups.emplace_back(inst, JointValues{});
      g = groups.end() - 1;
    }
    g->second[joint] = m.positions[i];
  }
  UpdateBatch b;
  for (auto& [inst, q] : groups) b.Joints(inst, q);
  return b;
}

semap_RelationChange ToSample(const ChangeLine& line) {
  semap_RelationChange s{};
  s.seq = line.seq;
  s.op = line.op;
  s.rel = Borrow(line.rel);
  s.subject = Borrow(line.subject);
  s.object = Borrow(line.object);
  s.has_value = line.value.has_value();
  s.value = line.value.value_or(0.0);
  s.label = Borrow(line.label);
  return s;
}

ChangeLine FromSample(const semap_RelationChange& s) {
  ChangeLine l;
  l.seq = s.seq;
  l.op = s.op;
  l.rel = Str(s.rel);
  l.subject = Str(s.subject);
  l.object = Str(s.object);
  if (s.has_value) l.value = s.value;
  l.label = Str(s.label);
  return l;
}

semap_RelationFact ToFactSample(const ChangeLine& line) {
  semap_RelationFact s{};
  s.rel = Borrow(line.rel);
  s.subject = Borrow(line.subject);
  s.object = Borrow(line.object);
  s.has_value = line.value.has_value();
  s.value = line.value.value_or(0.0);
  s.label = Borrow(line.label);
  s.seq = line.seq;
  return s;
}

ChangeLine FromFactSample(const semap_RelationFact& s) {
  ChangeLine l;
  l.seq = s.seq;
  l.op = '+';
  l.rel = Str(s.rel);
  l.subject = Str(s.subject);
  l.object = Str(s.object);
  if (s.has_value) l.value = s.value;
  l.label = Str(s.label);
  return l;
}

namespace {

// The text options a QueryRequest carries, one line each.
struct QueryField {
  std::string QueryOptions::*option;
  char* semap_QueryRequest::*sample;
};
constexpr std::array<QueryField, 18> kQueryFields = {{
    {&QueryOptions::test, &semap_QueryRequest::test},
    {&QueryOptions::subject, &semap_QueryRequest::subject},
    {&QueryOptions::object, &semap_QueryRequest::object},
    {&QueryOptions::subject_geometry, &semap_QueryRequest::subject_geometry},
    {&QueryOptions::object_geometry, &semap_QueryRequest::object_geometry},
    {&QueryOptions::geometry, &semap_QueryRequest::geometry},
    {&QueryOptions::range, &semap_QueryRequest::range},
    {&QueryOptions::gap, &semap_QueryRequest::gap},
    {&QueryOptions::mode, &semap_QueryRequest::mode},
    {&QueryOptions::model, &semap_QueryRequest::model},
    {&QueryOptions::scale, &semap_QueryRequest::scale},
    {&QueryOptions::frame, &semap_QueryRequest::frame},
    {&QueryOptions::sort, &semap_QueryRequest::sort},
    {&QueryOptions::min, &semap_QueryRequest::min},
    {&QueryOptions::max, &semap_QueryRequest::max},
    {&QueryOptions::limit, &semap_QueryRequest::limit},
    {&QueryOptions::nearest_to, &semap_QueryRequest::nearest_to},
    {&QueryOptions::k, &semap_QueryRequest::k},
}};

}  // namespace

semap_QueryRequest ToSample(const QueryOptions& options) {
  semap_QueryRequest s{};
  for (const QueryField& f : kQueryFields) {
    s.*f.sample = const_cast<char*>((options.*f.option).c_str());
  }
  s.per_link = options.per_link;
  return s;
}

QueryOptions FromSample(const semap_QueryRequest& s) {
  QueryOptions o;
  for (const QueryField& f : kQueryFields) o.*f.option = Str(s.*f.sample);
  o.per_link = s.per_link;
  return o;
}

}  // namespace semap::dds::internal
