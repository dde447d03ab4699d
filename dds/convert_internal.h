// SPDX-License-Identifier: Apache-2.0
// Internal to dds/: turns received samples (semap's IDL types and the ROS 2
// messages) into UpdateBatch values at the edge, and ChangeLine values into
// samples. Samples written from C++ borrow the strings of the C++ values
// (dds_write copies), so they must not outlive them.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/query/query_options.h"
#include "core/query/relation_spec.h"
#include "core/world/world.h"
#include "incremental/update_batch.h"
#include "ros2.h"
#include "semap.h"

namespace semap::dds::internal {

/** One sample as a batch, or the reason it cannot be one. `what` names the
 * sample in messages, e.g. `PoseUpdate "mug3"`. */
Expected<incremental::UpdateBatch> ToBatch(const semap_PoseUpdate& s);
Expected<incremental::UpdateBatch> ToBatch(const semap_JointUpdate& s);
Expected<incremental::UpdateBatch> ToBatch(const semap_ObjectCommand& s);
Expected<incremental::UpdateBatch> ToBatch(const semap_GnssFix& s);
/** A Batch sample's updates in its `order`; kBadValue when `order` does
 * not take every element exactly once, or the first element's error,
 * located `Batch update K, ...`. */
Expected<incremental::UpdateBatch> ToBatch(const semap_Batch& s);

/** The system clock as a ROS header stamp (what ROS nodes stamp with). */
builtin_interfaces_msg_dds__Time_ RosNow();

/** Strips the leading '/' of a ROS frame id (tf2 does not allow it, old
 * publishers send it). */
std::string RosFrameName(const char* frame_id);

/**
 * The transforms of a TFMessage that drive semap frames: a transform whose
 * child_frame_id names a semap frame whose current parent is named
 * header.frame_id becomes a PoseUpdate of that frame (X_PF = the transform).
 * Every other transform is skipped and counted in `ignored`.
 */
incremental::UpdateBatch TfToBatch(const tf2_msgs_msg_dds__TFMessage_& m,
                                   const World& world, uint64_t* ignored);

/** One transform of a TFMessage as values: what the intake thread keeps
 * (the world is not needed until it is applied). */
struct TfTransform {
  std::string parent;  // header.frame_id, without a leading '/'
  std::string child;   // child_frame_id, likewise
  incremental::PoseValue pose;
};
std::vector<TfTransform> DecodeTf(const tf2_msgs_msg_dds__TFMessage_& m);
/** TfToBatch on decoded transforms. */
incremental::UpdateBatch TfToBatch(const std::vector<TfTransform>& transforms,
                                   const World& world, uint64_t* ignored);

/** A JointState's names and positions as values. */
struct JointStateValues {
  std::vector<std::string> names;
  std::vector<double> positions;
};
JointStateValues DecodeJointState(const sensor_msgs_msg_dds__JointState_& m);

/** A NavSatFix as received: the frame (leading '/' stripped), the fix
 * without heading, and NavSatStatus.status. */
struct NavSatFixValues {
  std::string frame;
  GnssFix fix;
  int status = 0;
};
NavSatFixValues DecodeNavSatFix(const sensor_msgs_msg_dds__NavSatFix_& m);

/**
 * A NavSatFix as a batch of one `gnss` update without heading (the frame
 * keeps its orientation), or an empty batch, counted in `ignored`, when
 * the receiver has no fix (status < 0, STATUS_FIX) or frame_id names no
 * semap frame. A NaN altitude (none) is the map origin's altitude.
 */
incremental::UpdateBatch NavSatFixToBatch(const NavSatFixValues& m,
                                          const World& world,
                                          uint64_t* ignored);

/**
 * Maps ROS joint names to (instance, joint): "instance/joint" names that
 * joint of that instance; a bare name maps to the one instance whose model
 * has a movable joint of that name (ambiguous or unknown bare names are
 * skipped). Rebuild after instances were added or removed.
 */
class JointIndex {
 public:
  void Rebuild(const World& world);
  /** Joint updates of a JointState (grouped per instance, in first-seen
   * order). kBadValue when name and position lengths differ or a position
   * is missing; unmatched names are counted in `ignored`. */
  Expected<incremental::UpdateBatch> ToBatch(
      const sensor_msgs_msg_dds__JointState_& m, const World& world,
      uint64_t* ignored) const;
  Expected<incremental::UpdateBatch> ToBatch(const JointStateValues& m,
                                             const World& world,
                                             uint64_t* ignored) const;

 private:
  std::map<std::string, std::string> bare_;  // joint -> instance ("" = ambiguous)
};

/** A RelationChange sample borrowing `line`'s strings. */
semap_RelationChange ToSample(const ChangeLine& line);
ChangeLine FromSample(const semap_RelationChange& s);
/** The RelationFact of a `+`/`~` line (or the key of a `-` line). */
semap_RelationFact ToFactSample(const ChangeLine& line);
ChangeLine FromFactSample(const semap_RelationFact& s);

/** A QueryRequest borrowing the options' strings (ids left zero). */
semap_QueryRequest ToSample(const QueryOptions& options);
QueryOptions FromSample(const semap_QueryRequest& s);

}  // namespace semap::dds::internal
