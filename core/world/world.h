// SPDX-License-Identifier: Apache-2.0
// World: the semantic map's state. It owns the taxonomy, the model library,
// the frame tree and the instances (a model placed in a frame with joint
// positions), and serves each instance's geometry in world coordinates from
// a cache that is filled on demand and refreshed only when the world version
// of a frame it depends on changed. Every mutator validates first and leaves
// the world unchanged on error.
#pragma once

#include <cstdint>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/common/error.h"
#include "core/common/geodetic.h"
#include "core/common/id.h"
#include "core/common/pose.h"
#include "core/frames/frame_tree.h"
#include "core/geometry/geometry_set.h"
#include "core/model/model.h"
#include "core/world/taxonomy.h"

namespace semap {

/** Joint positions by joint name (radians or metres). */
using JointValues = std::map<std::string, double>;

/**
 * One object instance: a model placed in the frame tree. The instance frame
 * is the frame of the model's root link and carries the instance's name;
 * every other link has its own frame "instance/link" below its parent link's
 * frame, at X_PL = joint.origin * Model::JointMotion(joint, q).
 */
class Instance {
 public:
  // Copyable and movable value type (the World hands out const references).
  Instance() = default;
  Instance(const Instance&) = default;
  Instance& operator=(const Instance&) = default;
  Instance(Instance&&) = default;
  Instance& operator=(Instance&&) = default;

  const std::string& name() const { return name_; }
  ModelId model() const { return model_; }
  /** The instance frame (= the root link's frame). */
  FrameId frame() const { return frame_; }
  /** The frame of link `link` (index into Model::links); the instance frame
   * for the root link. @pre 0 <= link < number of links of the model */
  FrameId link_frame(int link) const {
    return link_frames_.empty() ? frame_ : link_frames_[link];
  }
  /** Frames by link index; empty for single-link models. */
  const std::vector<FrameId>& link_frames() const { return link_frames_; }
  /** Current position of every joint, by joint index (0 for fixed joints);
   * empty for models without joints. */
  const std::vector<double>& joint_positions() const { return q_; }
  /** Classes the rules derived for it (taxonomy indices, sorted), beyond
   * its model's class; see World::SetDerivedClass. */
  const std::vector<int>& derived_classes() const { return derived_; }

 private:
  friend class World;
  std::string name_;
  ModelId model_;
  FrameId frame_;
  std::vector<FrameId> link_frames_;
  std::vector<double> q_;
  std::vector<int> derived_;
};

/**
 * Models, frames and instances, with world-frame geometry on demand.
 *
 * Ids: InstanceId is index + generation like FrameId, so an id kept past
 * RemoveInstance is detected (contains() false, mutators kUnknownInstance).
 * Models are never removed. Accessors taking an id require a live one and
 * abort through SEMAP_DEMAND otherwise.
 *
 * Classes: AddModel adds the model's class to the taxonomy as an implicit
 * root when it is unknown (Taxonomy::EnsureClass); declaring it later with
 * AddClass may give it a parent. An empty class name is not added.
 *
 * Memory: an instance stores its name, ids and joint positions; link meshes
 * and geometry sets stay in the (shared) model. World-frame geometry is
 * computed on first request and cached per instance.
 *
 * Thread safety: none. The const geometry and pose accessors fill caches.
 */
class World {
 public:
  // Move-only: instances' caches are owned uniquely.
  World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  World(World&&) = default;
  World& operator=(World&&) = default;
  ~World();

  /** Reserves room for `num_instances` single-link instances and frames. */
  void Reserve(size_t num_instances);

  // ---- Taxonomy --------------------------------------------------------

  /** The WGS84 point of the map frame's origin, when the scene gives one
   * (`gnss` updates need it). */
  const std::optional<GeodeticOrigin>& geodetic_origin() const {
    return geodetic_origin_;
  }
  void set_geodetic_origin(std::optional<GeodeticOrigin> origin) {
    geodetic_origin_ = origin;
  }

  Taxonomy& taxonomy() { return taxonomy_; }
  const Taxonomy& taxonomy() const { return taxonomy_; }

  // ---- Models ----------------------------------------------------------

  /**
   * Adds a model to the library; its class joins the taxonomy (see above).
   * @pre model.Finalize() was called.
   * @returns the id, or kBadValue (empty name, no links),
   *   kDuplicateName (a model with that name exists), kInvalidState (the
   *   model was not finalized); the world unchanged on error.
   */
  Expected<ModelId> AddModel(Model model);
  std::optional<ModelId> FindModel(const std::string& name) const;
  /** @pre id came from AddModel. The reference stays valid. */
  const Model& model(ModelId id) const;
  size_t num_models() const { return models_.size(); }

  // ---- Frames ----------------------------------------------------------

  const FrameTree& frame_tree() const { return frames_; }

  /**
   * Adds a plain (non-instance) frame, e.g. a room or a table top.
   * @returns as FrameTree::AddFrame.
   */
  Expected<FrameId> AddFrame(const std::string& name, FrameId parent,
                             const Transform& X_PF);

  /**
   * Removes a plain frame and its subtree.
   * @returns kUnknownFrame, kInvalidState (the root, an instance's frame, or
   *   a subtree that holds an instance: remove or move those first); the
   *   world unchanged on error.
   */
  Expected<void> RemoveFrame(FrameId frame);

  /**
   * Sets X_PF of a plain frame or an instance frame.
   * @returns kUnknownFrame, kInvalidState (the root, or a link frame, which
   *   follows its joint), kNotANumber, kBadValue; unchanged on error.
   * Invalidates: world poses, world versions and cached geometry of the
   *   frame's subtree (including instances attached below it).
   */
  Expected<void> SetPose(FrameId frame, const Transform& X_PF);
  /** SetPose of the instance frame; kUnknownInstance for a stale id. */
  Expected<void> SetPose(InstanceId instance, const Transform& X_PI);
  /** As SetPose, with the pose given in the world frame. */
  Expected<void> SetWorldPose(FrameId frame, const Transform& X_WF);
  Expected<void> SetWorldPose(InstanceId instance, const Transform& X_WI);

  /**
   * FrameTree::RestoreWorldPose, for undoing a batch: the cached world
   * pose a frame had, bit for bit. @pre as FrameTree::RestoreWorldPose
   * Invalidates: as FrameTree::RestoreWorldPose, and through the versions
   *   the cached geometry of the instances owning those frames.
   */
  void RestoreWorldPose(FrameId frame, const Transform& X_WF);

  /**
   * Moves a plain or instance frame (with everything attached below it)
   * under `new_parent`.
   * @returns kUnknownFrame, kInvalidState (root or link frame), kCycle (the
   *   new parent is the frame or below it, e.g. the instance's own link);
   *   unchanged on error.
   * Invalidates: kRelative: as SetPose. kWorld: nothing.
   */
  Expected<void> Reparent(FrameId frame, FrameId new_parent, KeepPose keep);
  /** Reparent of the instance frame; kUnknownInstance for a stale id. */
  Expected<void> Reparent(InstanceId instance, FrameId new_parent,
                          KeepPose keep);

  // ---- Instances -------------------------------------------------------

  /**
   * Places `model` at X_PI in `parent`, creating the instance frame `name`
   * and one frame "name/link" per non-root link. Joints not given get 0,
   * clamped into their limits.
   * @returns the id, or every problem found: kUnknownModel, kUnknownFrame
   *   (parent), kBadValue (empty name; non-rigid X_PI; a value for a fixed
   *   joint; a revolute or prismatic position outside its limits, naming the
   *   joint, the value and the limits), kDuplicateName (the name or a link
   *   frame name is already a frame's), kUnknownJoint, kNotANumber; the
   *   world unchanged on error.
   */
  Expected<InstanceId> AddInstance(const std::string& name, ModelId model,
                                   FrameId parent, const Transform& X_PI,
                                   const JointValues& joints = {});

  /**
   * Removes the instance and its frames. Frames attached below it that are
   * not its own (other instances, plain frames: a mug in a drawer) are first
   * re-parented to the instance's parent frame keeping their world pose.
   * @returns kUnknownInstance; the world unchanged on error.
   * Invalidates: the id, its frames' ids and its cached geometry; world
   *   versions of re-parented frames do not change.
   */
  Expected<void> RemoveInstance(InstanceId instance);

  /**
   * Sets the given joints; other joints keep their positions.
   * @returns kUnknownInstance, kUnknownJoint, kNotANumber, kBadValue (fixed
   *   joint, outside limits); the world unchanged on error.
   * Invalidates: world poses, versions and cached geometry of the link
   *   frames below the joints whose value changed (and anything attached
   *   below them); nothing else.
   */
  Expected<void> SetJointPositions(InstanceId instance,
                                   const JointValues& joints);

  std::optional<InstanceId> FindInstance(const std::string& name) const;

  /**
   * Makes `cls` one of the instance's derived classes (`member`) or not.
   * Derived classes come from rules (rules/): a derived Office makes the
   * instance an Office and, through the taxonomy, a Room. They change no
   * geometry and no version; a new instance has none.
   * @returns whether membership changed; kUnknownInstance, kUnknownClass
   *   (`cls` is not in the taxonomy); unchanged on error.
   */
  Expected<bool> SetDerivedClass(InstanceId id, const std::string& cls,
                                 bool member);
  /**
   * Whether the instance is-a class `cls` (a taxonomy index): through its
   * model's class or one of its derived classes. @pre contains(id)
   */
  bool IsA(InstanceId id, int cls) const;
  /** IsA by class name; false for an unknown class. @pre contains(id) */
  bool IsA(InstanceId id, const std::string& cls) const;

  /** The instance owning `frame` (its instance frame or a link frame). */
  std::optional<InstanceId> instance_of(FrameId frame) const;
  bool contains(InstanceId id) const;
  /** @pre contains(id). The reference is valid until the next mutation. */
  const Instance& instance(InstanceId id) const;
  size_t num_instances() const { return num_instances_; }

  /** X_WI of the instance frame. @pre contains(id) */
  const Transform& world_pose(InstanceId id) const;

  /**
   * A value that changes whenever the instance's world geometry may have
   * changed (pose of any of its frames, joint motion): the largest world
   * version of its frames. @pre contains(id)
   */
  uint64_t geometry_version(InstanceId id) const;

  /**
   * The whole object's geometry in world coordinates: for one link, the
   * link's set mapped by the link frame's world pose; for several, the merge
   * of the mapped link sets (position = instance frame origin). Cached;
   * recomputed only when geometry_version(id) changed.
   * @returns nullptr when no link of the model has geometry. The pointer
   *   stays valid while the instance exists; its contents are refreshed by a
   *   later call after a change.
   * @pre contains(id)
   */
  const GeometrySet* geometry(InstanceId id) const;

  /**
   * One link's geometry in world coordinates; cached, recomputed only when
   * the link frame's world version changed.
   * @returns nullptr when the link has no shapes.
   * @pre contains(id), 0 <= link < number of links
   */
  const GeometrySet* link_geometry(InstanceId id, int link) const;

  /** Forward range over the live instances in slot order. */
  class InstanceRange {
   public:
    class iterator {
     public:
      using iterator_category = std::forward_iterator_tag;
      using value_type = InstanceId;
      using difference_type = std::ptrdiff_t;
      using pointer = const InstanceId*;
      using reference = InstanceId;

      iterator() = default;
      InstanceId operator*() const {
        return InstanceId::FromIndex(index_, world_->generation_[index_]);
      }
      iterator& operator++() {
        ++index_;
        Skip();
        return *this;
      }
      iterator operator++(int) {
        iterator old = *this;
        ++*this;
        return old;
      }
      friend bool operator==(const iterator& a, const iterator& b) {
        return a.index_ == b.index_;
      }

     private:
      friend class InstanceRange;
      iterator(const World* world, uint32_t index)
          : world_(world), index_(index) {
        Skip();
      }
      void Skip() {
        while (index_ < world_->alive_.size() && !world_->alive_[index_]) {
          ++index_;
        }
      }
      const World* world_ = nullptr;
      uint32_t index_ = 0;
    };

    iterator begin() const { return iterator(world_, 0); }
    iterator end() const {
      return iterator(world_, static_cast<uint32_t>(world_->alive_.size()));
    }

   private:
    friend class World;
    explicit InstanceRange(const World* world) : world_(world) {}
    const World* world_;
  };

  /** The live instances. Invalidated by AddInstance and RemoveInstance. */
  InstanceRange instances() const { return InstanceRange(this); }

 private:
  static constexpr uint32_t kNone = 0xffffffffu;

  // What the World derives once per model.
  struct ModelEntry {
    std::unique_ptr<const Model> model;
    std::vector<int> joint_of_child;  // link -> joint whose child it is, -1
    std::vector<int> link_order;      // root first, parents before children
    bool has_geometry = false;
    // Merged instance-frame geometry by joint positions, shared by every
    // instance in the same configuration (most articulated objects rest at
    // the same joint values); at most kMaxSharedConfigurations entries.
    mutable std::map<std::vector<double>, std::shared_ptr<const GeometrySet>>
        local_by_q;
  };
  static constexpr size_t kMaxSharedConfigurations = 64;

  // World-frame geometry of one instance, filled on demand.
  struct GeometryCache {
    std::optional<GeometrySet> whole;
    uint64_t whole_version = 0;
    std::vector<std::optional<GeometrySet>> links;  // multi-link only
    std::vector<uint64_t> link_versions;
    // Multi-link with movable joints: the merged set in the instance frame
    // for the joint positions `local_q` (rigid models use the model's rest
    // geometry instead), so a pose change only maps it, never re-merges.
    std::shared_ptr<const GeometrySet> local;
    std::vector<double> local_q;
  };

  Expected<void> CheckInstance(InstanceId id,
                               const std::string& location) const;
  // kInvalidState when `frame` is a non-root link frame or the root.
  Expected<void> CheckMovableFrame(FrameId frame,
                                   const std::string& location) const;
  // Validates `joints` against the model and, on success, fills `q` (which
  // holds the current positions on entry) and `changed` (joint indices whose
  // value differs from the entry value).
  void ValidateJoints(const Model& model, const JointValues& joints,
                      const std::string& location,
                      std::vector<ErrorInfo>* errors, std::vector<double>* q,
                      std::vector<int>* changed) const;
  void SetOwner(FrameId frame, uint32_t instance);
  GeometryCache& cache(uint32_t index) const;
  const GeometrySet& LocalGeometry(const Instance& inst,
                                   const ModelEntry& entry,
                                   GeometryCache& c) const;

  Taxonomy taxonomy_;
  std::optional<GeodeticOrigin> geodetic_origin_;
  std::vector<ModelEntry> models_;
  std::unordered_map<std::string, uint32_t> model_index_;
  FrameTree frames_;

  // Instance slots, indexed by InstanceId::index().
  std::vector<Instance> instances_;
  std::vector<uint32_t> generation_;
  std::vector<uint8_t> alive_;
  std::vector<uint32_t> free_slots_;
  size_t num_instances_ = 0;
  mutable std::vector<std::unique_ptr<GeometryCache>> caches_;
  // Frame slot -> owning instance slot (kNone for plain frames).
  std::vector<uint32_t> frame_owner_;
};

}  // namespace semap
