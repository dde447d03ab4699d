// SPDX-License-Identifier: Apache-2.0
// libFuzzer harness of DDS sample conversion (dds/convert.cpp): the input
// drives up to 8 samples — semap PoseUpdate, JointUpdate, ObjectCommand,
// GnssFix, Batch (of those four, with an arbitrary order string), ROS 2
// TFMessage, JointState and NavSatFix — with frame, joint and instance names
// from the world of fuzz/fuzz_world.yaml or arbitrary, and arbitrary doubles
// (NaN, infinities, denormals included). Each converted batch is applied to
// an engine; a refused one must change nothing (fuzz_util.h).
#include <fuzzer/FuzzedDataProvider.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <deque>
#include <string>
#include <vector>

#include "dds/convert_internal.h"
#include "fuzz/fuzz_util.h"

namespace {

using semap::incremental::UpdateBatch;

const char* const kNames[] = {
    "mug1",     "mug2",      "table1",         "cabinet1", "room1",
    "map",      "/mug1",     "slide",          "cabinet1/slide",
    "cabinet1/carcass",      "cabinet1/drawer", "mug9",    "",
    "mug",      "table",     "cabinet1/nope",  "//mug2",   "add",
    "remove",   "reparent"};

// Owns every string a sample points into (a deque keeps them in place).
struct Strings {
  std::deque<std::string> held;
  char* Name(FuzzedDataProvider& in) {
    if (in.ConsumeBool()) {
      held.push_back(in.ConsumeRandomLengthString(24));
    } else {
      held.emplace_back(
          kNames[in.ConsumeIntegralInRange<size_t>(0, std::size(kNames) - 1)]);
    }
    return held.back().data();
  }
};

double Number(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 3)) {
    case 0: return in.ConsumeFloatingPointInRange(-2.0, 2.0);
    case 1: return in.ConsumeFloatingPointInRange(-1e3, 1e3);
    case 2: return in.ConsumeIntegralInRange(-1, 1);
    default: {
      const uint64_t bits = in.ConsumeIntegral<uint64_t>();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
  }
}

// Parallel joint names and positions (their lengths may differ).
struct NamedPositions {
  std::vector<char*> names;
  std::vector<double> positions;
  NamedPositions(FuzzedDataProvider& in, Strings& strings)
      : names(in.ConsumeIntegralInRange(0, 4)) {
    for (char*& p : names) p = strings.Name(in);
    positions.resize(in.ConsumeIntegralInRange(0, 4));
    for (double& v : positions) v = Number(in);
  }
  template <typename NameSeq, typename PositionSeq>
  void Fill(NameSeq* n, PositionSeq* p) {
    n->_length = n->_maximum = static_cast<uint32_t>(names.size());
    n->_buffer = names.data();
    p->_length = p->_maximum = static_cast<uint32_t>(positions.size());
    p->_buffer = positions.data();
  }
};

semap_PoseUpdate Pose(FuzzedDataProvider& in, Strings& strings) {
  semap_PoseUpdate s{};
  s.frame = strings.Name(in);
  for (double& v : s.position) v = Number(in);
  for (double& v : s.orientation) v = Number(in);
  return s;
}

semap_ObjectCommand Command(FuzzedDataProvider& in, Strings& strings) {
  semap_ObjectCommand s{};
  s.op = strings.Name(in);
  s.name = strings.Name(in);
  s.model = strings.Name(in);
  s.parent = strings.Name(in);
  for (double& v : s.position) v = Number(in);
  for (double& v : s.orientation) v = Number(in);
  return s;
}

// A fix near the fuzz world's geodetic origin, or arbitrary numbers.
semap_GnssFix Fix(FuzzedDataProvider& in, Strings& strings) {
  semap_GnssFix s{};
  s.frame = strings.Name(in);
  const bool near = in.ConsumeBool();
  s.latitude = near ? 52.2833 + in.ConsumeFloatingPointInRange(-1e-4, 1e-4)
                    : Number(in);
  s.longitude = near ? 8.05 + in.ConsumeFloatingPointInRange(-1e-4, 1e-4)
                     : Number(in);
  s.altitude = Number(in);
  s.has_heading = in.ConsumeBool();
  s.heading = Number(in);
  return s;
}

// The elements of a Batch sample and its order string (arbitrary letters).
struct BatchParts {
  std::vector<semap_ObjectCommand> commands;
  std::vector<semap_PoseUpdate> poses;
  std::vector<NamedPositions> positions;
  std::vector<semap_JointUpdate> joints;
  std::vector<semap_GnssFix> fixes;
  std::string order;
  BatchParts(FuzzedDataProvider& in, Strings& strings) {
    commands.resize(in.ConsumeIntegralInRange(0, 2));
    for (auto& c : commands) c = Command(in, strings);
    poses.resize(in.ConsumeIntegralInRange(0, 3));
    for (auto& p : poses) p = Pose(in, strings);
    const int n = in.ConsumeIntegralInRange(0, 2);
    positions.reserve(n);
    for (int i = 0; i < n; ++i) {
      semap_JointUpdate j{};
      j.instance = strings.Name(in);
      positions.emplace_back(in, strings).Fill(&j.names, &j.positions);
      joints.push_back(j);
    }
    fixes.resize(in.ConsumeIntegralInRange(0, 3));
    for (auto& f : fixes) f = Fix(in, strings);
    order = in.ConsumeRandomLengthString(10);
  }
  template <typename Seq, typename T>
  static void Point(Seq* seq, std::vector<T>& v) {
    seq->_length = seq->_maximum = static_cast<uint32_t>(v.size());
    seq->_buffer = v.data();
  }
  semap_Batch Sample() {
    semap_Batch s{};
    Point(&s.commands, commands);
    Point(&s.poses, poses);
    Point(&s.joints, joints);
    Point(&s.fixes, fixes);
    s.order = order.data();
    return s;
  }
};

void Apply(semap::incremental::Engine& engine,
           const semap::Expected<UpdateBatch>& batch) {
  if (!batch.has_value()) {
    if (batch.errors().empty()) semap::fuzz::Die("refused without error");
    return;
  }
  semap::fuzz::ApplyAndCheck(engine, *batch);
}

}  // namespace

// The shared engine is built before the first input, outside its timeout.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)semap::fuzz::SharedEngine();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace internal = semap::dds::internal;
  FuzzedDataProvider in(data, size);
  semap::incremental::Engine& engine = semap::fuzz::SharedEngine();
  internal::JointIndex joints;
  joints.Rebuild(engine.world());
  for (int n = 0; n < 8 && in.remaining_bytes() > 0; ++n) {
    Strings strings;
    switch (in.ConsumeIntegralInRange(0, 7)) {
      case 0: {
        Apply(engine, internal::ToBatch(Pose(in, strings)));
        break;
      }
      case 1: {
        semap_JointUpdate s{};
        s.instance = strings.Name(in);
        NamedPositions q(in, strings);
        q.Fill(&s.names, &s.positions);
        Apply(engine, internal::ToBatch(s));
        break;
      }
      case 2: {
        Apply(engine, internal::ToBatch(Command(in, strings)));
        joints.Rebuild(engine.world());
        break;
      }
      case 5: {
        Apply(engine, internal::ToBatch(Fix(in, strings)));
        break;
      }
      case 7: {
        const semap_GnssFix f = Fix(in, strings);
        sensor_msgs_msg_dds__NavSatFix_ m{};
        m.header_.frame_id_ = f.frame;
        m.status_.status_ = in.ConsumeIntegralInRange<int8_t>(-2, 2);
        m.latitude_ = f.latitude;
        m.longitude_ = f.longitude;
        m.altitude_ = in.ConsumeBool() ? f.altitude : std::nan("");
        uint64_t ignored = 0;
        const UpdateBatch batch = internal::NavSatFixToBatch(
            internal::DecodeNavSatFix(m), engine.world(), &ignored);
        if (ignored + batch.size() != 1) semap::fuzz::Die("fix neither ignored nor sent");
        semap::fuzz::ApplyAndCheck(engine, batch);
        break;
      }
      case 6: {
        BatchParts parts(in, strings);
        Apply(engine, internal::ToBatch(parts.Sample()));
        joints.Rebuild(engine.world());
        break;
      }
      case 3: {
        std::vector<geometry_msgs_msg_dds__TransformStamped_> transforms(
            in.ConsumeIntegralInRange(0, 4));
        for (auto& t : transforms) {
          t.header_.frame_id_ = strings.Name(in);
          t.child_frame_id_ = strings.Name(in);
          t.transform_.translation_.x_ = Number(in);
          t.transform_.translation_.y_ = Number(in);
          t.transform_.translation_.z_ = Number(in);
          t.transform_.rotation_.x_ = Number(in);
          t.transform_.rotation_.y_ = Number(in);
          t.transform_.rotation_.z_ = Number(in);
          t.transform_.rotation_.w_ = Number(in);
        }
        tf2_msgs_msg_dds__TFMessage_ m{};
        m.transforms_._length = m.transforms_._maximum =
            static_cast<uint32_t>(transforms.size());
        m.transforms_._buffer = transforms.data();
        uint64_t ignored = 0;
        const UpdateBatch batch =
            internal::TfToBatch(m, engine.world(), &ignored);
        if (ignored > transforms.size()) semap::fuzz::Die("ignored > sent");
        semap::fuzz::ApplyAndCheck(engine, batch);
        break;
      }
      default: {
        NamedPositions q(in, strings);
        sensor_msgs_msg_dds__JointState_ m{};
        m.header_.frame_id_ = strings.Name(in);
        q.Fill(&m.name_, &m.position_);
        uint64_t ignored = 0;
        Apply(engine, joints.ToBatch(m, engine.world(), &ignored));
        break;
      }
    }
  }
  return 0;
}
