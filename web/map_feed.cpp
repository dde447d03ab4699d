// SPDX-License-Identifier: Apache-2.0
// MapFeed: the observer's copy step, the readers' fold and the event ring.
#include "web/map_feed.h"

#include <set>
#include <type_traits>
#include <utility>
#include <variant>

namespace semap::web {
namespace {

// Names of the instances owning `frame` or any frame below it.
void AddInstancesBelow(const World& world, const std::string& frame,
                       std::set<std::string>& names) {
  const std::optional<FrameId> id = world.frame_tree().Find(frame);
  if (!id) return;
  for (FrameId f : world.frame_tree().Subtree(*id)) {
    if (const std::optional<InstanceId> owner = world.instance_of(f)) {
      names.insert(world.instance(*owner).name());
    }
  }
}

// The instances a batch can have moved, added or removed.
std::set<std::string> TouchedInstances(const World& world,
                                       const incremental::UpdateBatch& batch) {
  std::set<std::string> names;
  for (const incremental::Update& update : batch.updates) {
    std::visit(
        [&](const auto& u) {
          using T = std::decay_t<decltype(u)>;
          if constexpr (std::is_same_v<T, incremental::PoseUpdate> ||
                        std::is_same_v<T, incremental::GnssUpdate> ||
                        std::is_same_v<T, incremental::ReparentUpdate>) {
            AddInstancesBelow(world, u.frame, names);
          } else if constexpr (std::is_same_v<T, incremental::JointsUpdate>) {
            names.insert(u.instance);
          } else if constexpr (std::is_same_v<T, incremental::AddUpdate> ||
                               std::is_same_v<T, incremental::RemoveUpdate>) {
            names.insert(u.name);
          }
        },
        update.op);
  }
  return names;
}

}  // namespace

MapFeed::MapFeed(size_t keep_events) : keep_(keep_events) {}

MapFeed::~MapFeed() = default;

void MapFeed::Observe(const World& world,
                      const incremental::UpdateBatch* batch,
                      const incremental::ChangeSet& changes) {
  auto event = std::make_shared<FeedEvent>();
  event->seq = changes.seq;
  event->initial = batch == nullptr;
  event->changes = changes.changes;
  if (batch == nullptr) {
    for (InstanceId id : world.instances()) {
      event->moved.push_back(MakePlanItem(world, id));
    }
  } else {
    for (const std::string& name : TouchedInstances(world, *batch)) {
      if (const std::optional<InstanceId> id = world.FindInstance(name)) {
        event->moved.push_back(MakePlanItem(world, *id));
      } else {
        event->removed.push_back(name);
      }
    }
  }
  std::shared_ptr<const FeedEvent> shared = std::move(event);
  bool fold_here = false;
  {
    std::lock_guard<std::mutex> lock(queue_mu_);
    if (shared->initial) {
      started_ = true;
      first_seq_ = shared->seq;
      recent_.clear();
    } else {
      recent_.push_back(shared);
      if (recent_.size() > keep_) recent_.pop_front();
    }
    last_seq_ = shared->seq;
    pending_.push_back(shared);
    fold_here = pending_.size() > keep_;
  }
  queue_cv_.notify_all();
  // Nobody has read for a long time: fold here, so the queue stays bounded
  // (state before queue, the order the readers lock in).
  if (fold_here) {
    std::lock_guard<std::mutex> state_lock(state_mu_);
    std::vector<std::shared_ptr<const FeedEvent>> events;
    {
      std::lock_guard<std::mutex> lock(queue_mu_);
      events.swap(pending_);
    }
    FoldLocked(std::move(events));
  }
}

FeedState MapFeed::Current() {
  std::lock_guard<std::mutex> state_lock(state_mu_);
  std::vector<std::shared_ptr<const FeedEvent>> events;
  {
    std::lock_guard<std::mutex> lock(queue_mu_);
    events.swap(pending_);
  }
  FoldLocked(std::move(events));
  FeedState state;
  state.ready = ready_;
  state.seq = seq_;
  state.facts.reserve(facts_.size());
  for (const auto& [key, line] : facts_) state.facts.push_back(line);
  state.plan.items.reserve(items_.size());
  for (const auto& [name, item] : items_) state.plan.items.push_back(item);
  SortForDrawing(state.plan.items);
  return state;
}

FeedEvents MapFeed::After(uint64_t after, std::chrono::milliseconds wait) {
  std::unique_lock<std::mutex> lock(queue_mu_);
  queue_cv_.wait_for(lock, wait,
                     [&] { return closed_ || (started_ && last_seq_ != after); });
  FeedEvents out;
  out.closed = closed_;
  if (!started_) return out;
  // A seq before this map's first, after its last, or older than the
  // oldest batch kept cannot be continued from.
  out.gap = after < first_seq_ || after > last_seq_ ||
            (!recent_.empty() && recent_.front()->seq > after + 1);
  if (out.gap) return out;
  for (const auto& event : recent_) {
    if (event->seq > after) out.events.push_back(event);
  }
  return out;
}

void MapFeed::Close() {
  {
    std::lock_guard<std::mutex> lock(queue_mu_);
    closed_ = true;
  }
  queue_cv_.notify_all();
}

void MapFeed::FoldLocked(std::vector<std::shared_ptr<const FeedEvent>> events) {
  for (const auto& event : events) Fold(*event);
}

void MapFeed::Fold(const FeedEvent& event) {
  if (event.initial) {
    facts_.clear();
    items_.clear();
  }
  ready_ = true;
  seq_ = event.seq;
  for (const ChangeLine& line : event.changes) {
    FactKey key{line.rel, line.subject, line.object};
    if (line.op == '-') {
      facts_.erase(key);
    } else {
      facts_[std::move(key)] = line;
    }
  }
  for (const PlanItem& item : event.moved) items_[item.name] = item;
  for (const std::string& name : event.removed) items_.erase(name);
}

}  // namespace semap::web
