// SPDX-License-Identifier: Apache-2.0
// Typed integer ids: a distinct type per tag, invalid by default, hashable and
// printable. Dense tables pair an index with a generation so that a stale id
// is detected instead of aliasing a newer object in the same slot.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <ostream>

namespace semap {

template <class Tag>
class Id {
 public:
  // Copyable and movable value type.
  Id() = default;
  Id(const Id&) = default;
  Id& operator=(const Id&) = default;

  static constexpr Id FromIndex(uint32_t index, uint32_t generation = 0) {
    Id id;
    id.index_ = index;
    id.generation_ = generation;
    return id;
  }

  constexpr uint32_t index() const { return index_; }
  constexpr uint32_t generation() const { return generation_; }
  constexpr bool is_valid() const { return index_ != kInvalid; }

  friend constexpr bool operator==(Id a, Id b) = default;
  friend constexpr auto operator<=>(Id a, Id b) = default;

  friend std::ostream& operator<<(std::ostream& os, Id id) {
    if (!id.is_valid()) return os << "<invalid>";
    return os << id.index_ << "." << id.generation_;
  }

 private:
  static constexpr uint32_t kInvalid = std::numeric_limits<uint32_t>::max();
  uint32_t index_ = kInvalid;
  uint32_t generation_ = 0;
};

struct FrameTag;
struct InstanceTag;
struct ModelTag;
struct SpecTag;
struct FactTag;
using FrameId = Id<FrameTag>;
using InstanceId = Id<InstanceTag>;
using ModelId = Id<ModelTag>;
using SpecId = Id<SpecTag>;
using FactId = Id<FactTag>;

}  // namespace semap

template <class Tag>
struct std::hash<semap::Id<Tag>> {
  size_t operator()(semap::Id<Tag> id) const noexcept {
    return std::hash<uint64_t>()((uint64_t{id.generation()} << 32) |
                                 id.index());
  }
};
