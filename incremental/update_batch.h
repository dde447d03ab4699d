// SPDX-License-Identifier: Apache-2.0
// UpdateBatch: an ordered list of world and spec updates that the Engine
// applies all-or-nothing (docs/incremental.md), named by name as they arrive
// at the edge, plus the reader of the JSON-Lines update stream of DESIGN
// section 5. Values are kept as written (xyz, quaternion or rpy, joint
// values): checking them against the world (finite numbers, normalisable
// quaternions, known names, limits, cycles) is the Engine's validation step,
// so batches built through the C++ API are checked the same way.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/common/error.h"
#include "core/common/geodetic.h"
#include "core/common/pose.h"
#include "core/frames/frame_tree.h"
#include "core/query/relation_spec.h"
#include "core/world/world.h"

namespace semap::incremental {

/** A pose as written: xyz plus a quaternion [x, y, z, w] or rpy (or none:
 * identity rotation). Validated when the batch is applied. */
struct PoseValue {
  std::array<double, 3> xyz{0.0, 0.0, 0.0};
  std::optional<std::array<double, 4>> quat;
  std::optional<std::array<double, 3>> rpy;

  /** xyz plus the rotation of X (as a quaternion). */
  static PoseValue FromTransform(const Transform& X);

  friend bool operator==(const PoseValue&, const PoseValue&) = default;
};

/** `{"pose": {"frame", "xyz", "quat" | "rpy"}}`: X_PF of a frame. */
struct PoseUpdate {
  std::string frame;
  PoseValue pose;

  friend bool operator==(const PoseUpdate&, const PoseUpdate&) = default;
};

/**
 * `{"gnss": {"frame", "lat", "lon", "alt", "heading"}}`: a GNSS fix of a
 * frame whose parent is `map`, in a scene with a `geodetic_origin`
 * (core/common/geodetic.h: WGS84 degrees, metres above the ellipsoid,
 * heading in degrees clockwise from true north; `alt` defaults to 0; without
 * `heading` the frame keeps its orientation). The engine turns it into the
 * frame's map-frame pose (GnssPose).
 */
struct GnssUpdate {
  std::string frame;
  GnssFix fix;

  friend bool operator==(const GnssUpdate&, const GnssUpdate&) = default;
};

/** `{"joints": {"instance", "positions": {name: value}}}`. */
struct JointsUpdate {
  std::string instance;
  JointValues positions;

  friend bool operator==(const JointsUpdate&, const JointsUpdate&) = default;
};

/** `{"add": {"name", "model", "parent", "pose", "joints"}}`. */
struct AddUpdate {
  std::string name;
  std::string model;
  std::string parent = FrameTree::kRootName;
  PoseValue pose;
  JointValues joints;

  friend bool operator==(const AddUpdate&, const AddUpdate&) = default;
};

/** `{"remove": "name"}`: removes an instance (attached frames stay put). */
struct RemoveUpdate {
  std::string name;

  friend bool operator==(const RemoveUpdate&, const RemoveUpdate&) = default;
};

/** `{"reparent": {"frame", "parent", "keep": "world" | "relative"}}`. */
struct ReparentUpdate {
  std::string frame;
  std::string parent;
  KeepPose keep = KeepPose::kWorld;

  friend bool operator==(const ReparentUpdate&, const ReparentUpdate&) = default;
};

/** `{"add_relation": {scene-file relation object}}`. */
struct AddRelationUpdate {
  RelationSpecDesc spec;

  friend bool operator==(const AddRelationUpdate&,
                         const AddRelationUpdate&) = default;
};

/** `{"remove_relation": "name"}`. */
struct RemoveRelationUpdate {
  std::string name;

  friend bool operator==(const RemoveRelationUpdate&,
                         const RemoveRelationUpdate&) = default;
};

using UpdateOp =
    std::variant<PoseUpdate, JointsUpdate, AddUpdate, RemoveUpdate,
                 ReparentUpdate, AddRelationUpdate, RemoveRelationUpdate,
                 GnssUpdate>;

/** One update with where it came from. */
struct Update {
  UpdateOp op;
  /** 1-based line in the update stream; 0 when built through the API. */
  int line = 0;
  /** The optional `t` (seconds) of its line. */
  std::optional<double> t;
};

/**
 * An ordered list of updates applied all-or-nothing by Engine::Apply.
 * Copyable and movable value type.
 */
struct UpdateBatch {
  std::vector<Update> updates;

  bool empty() const { return updates.empty(); }
  size_t size() const { return updates.size(); }

  // Builders for API users and tests; each appends one update.
  UpdateBatch& Pose(const std::string& frame, const Transform& X_PF);
  UpdateBatch& Pose(const std::string& frame, const PoseValue& pose);
  UpdateBatch& Joints(const std::string& instance, const JointValues& q);
  UpdateBatch& Gnss(const std::string& frame, const GnssFix& fix);
  UpdateBatch& Add(const std::string& name, const std::string& model,
                   const std::string& parent, const Transform& X_PI,
                   const JointValues& joints = {});
  UpdateBatch& Remove(const std::string& name);
  UpdateBatch& Reparent(const std::string& frame, const std::string& parent,
                        KeepPose keep = KeepPose::kWorld);
  UpdateBatch& AddRelation(const RelationSpecDesc& spec);
  UpdateBatch& RemoveRelation(const std::string& name);
};

/** How lines of an update stream group into batches. */
enum class BatchGrouping {
  /** Every line is its own batch (`commit` keys are errors). */
  kEveryLine,
  /** Lines accumulate until a line with `"commit": true` closes the batch
   * (that line may carry an update or be `{"commit": true}` alone). */
  kCommit,
};

/**
 * Reads an update stream line by line (for files and pipes).
 * Copyable and movable value type.
 */
class UpdateStreamReader {
 public:
  explicit UpdateStreamReader(BatchGrouping grouping)
      : grouping_(grouping) {}

  /**
   * Reads the next line (without its newline). Blank lines are skipped.
   * @returns a closed batch, nothing (the line joined the open batch or was
   *   blank), or the errors of this line, each located as
   *   `update line N, <element>`: kParse (not JSON, not an object), kBadValue
   *   (unknown key, wrong type, several updates on one line), kMissingField;
   *   and the errors of a relation object as the scene loader reports them.
   *   After an error the open batch is dropped.
   */
  Expected<std::optional<UpdateBatch>> ReadLine(std::string_view line);

  /**
   * Ends the stream.
   * @returns kParse when a kCommit batch is still open (its first line
   *   is named); otherwise nothing.
   */
  Expected<void> Finish();

  int line_number() const { return line_; }

 private:
  BatchGrouping grouping_;
  int line_ = 0;
  bool open_ = false;
  int open_line_ = 0;
  UpdateBatch pending_;
};

/**
 * Parses a whole update stream. Grouping is kCommit when any line has a
 * `commit` key, else kEveryLine. Every line is checked and every error
 * returned (nothing when any line is bad).
 */
Expected<std::vector<UpdateBatch>> ParseUpdateStream(const std::string& text);

/**
 * The batch as update-stream lines (JSON Lines, each ending in a newline),
 * one per update in order, with its `t` where it has one, and
 * `"commit": true` on the last line, so that ParseUpdateStream and an
 * UpdateStreamReader in kCommit grouping read back exactly this batch (a
 * store keeps accepted batches so). Numbers are written shortest
 * round-trip; poses as given (xyz with quat or rpy). An empty batch is the
 * line `{"commit": true}`.
 * @pre every number is finite (as in a batch Engine::Apply accepted).
 */
std::string WriteUpdateLines(const UpdateBatch& batch);

/**
 * Parses one relation object (the scene file's `relations` entry, in JSON),
 * checking keys, types and the per-test parameters as the scene loader does.
 * Class and instance names are checked later, against the world.
 * @param location prefix of error locations, e.g. `update line 3`.
 */
Expected<RelationSpecDesc> ParseRelationJson(const std::string& json_text,
                                             const std::string& location);

}  // namespace semap::incremental
