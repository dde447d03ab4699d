// SPDX-License-Identifier: Apache-2.0
// TupleStore: a set of fixed-width tuples of encoded values with hash indexes
// on the bound-position masks the join plans use, so a lookup with some
// positions bound costs the size of its answer. Tuples live in a dense array;
// an open-addressing table maps each tuple to its slot, and each index maps
// a projected key to the head of an intrusive doubly linked list through the
// tuples with that key, so insert and erase are O(indexes) with no
// allocation once the tables have grown.
#pragma once

#include <array>
#include <cstdint>
#include <set>
#include <vector>

#include "rules/program_internal.h"

namespace semap::rules::internal {

struct Tuple {
  std::array<Val, kMaxArity> v{};
  Val& operator[](int i) { return v[i]; }
  Val operator[](int i) const { return v[i]; }
  friend bool operator==(const Tuple& a, const Tuple& b) {
    return ((a.v[0] ^ b.v[0]) | (a.v[1] ^ b.v[1]) | (a.v[2] ^ b.v[2]) | (a.v[3] ^ b.v[3])) == 0;
  }
};

struct TupleHash {
  size_t operator()(const Tuple& t) const {
    uint64_t h = 0;
    for (Val x : t.v) {
      h = (h ^ x) * 0x9E3779B97F4A7C15ull;
      h ^= h >> 29;
    }
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 32;
    return static_cast<size_t>(h);
  }
};

// Tuple -> uint32 with linear probing and backward-shift deletion.
class FlatMap {
 public:
  static constexpr uint32_t kEmpty = 0xFFFFFFFFu;

  size_t size() const { return size_; }

  const uint32_t* Find(const Tuple& k) const {
    if (size_ == 0) return nullptr;
    size_t i = TupleHash{}(k) & mask_;
    while (true) {
      const Slot& s = slots_[i];
      if (s.value == kEmpty) return nullptr;
      if (s.key == k) return &s.value;
      i = (i + 1) & mask_;
    }
  }
  uint32_t* Find(const Tuple& k) {
    return const_cast<uint32_t*>(static_cast<const FlatMap*>(this)->Find(k));
  }

  // Returns the value slot and whether it was inserted (then holds `v`).
  std::pair<uint32_t*, bool> Insert(const Tuple& k, uint32_t v) {
    if ((size_ + 1) * 2 > slots_.size()) Grow();
    size_t i = TupleHash{}(k) & mask_;
    while (true) {
      Slot& s = slots_[i];
      if (s.value == kEmpty) {
        s.key = k;
        s.value = v;
        ++size_;
        return {&s.value, true};
      }
      if (s.key == k) return {&s.value, false};
      i = (i + 1) & mask_;
    }
  }

  bool Erase(const Tuple& k) {
    if (size_ == 0) return false;
    size_t i = TupleHash{}(k) & mask_;
    while (true) {
      Slot& s = slots_[i];
      if (s.value == kEmpty) return false;
      if (s.key == k) break;
      i = (i + 1) & mask_;
    }
    // Backward shift: move later entries of the run into the hole.
    size_t hole = i;
    size_t j = i;
    while (true) {
      j = (j + 1) & mask_;
      Slot& s = slots_[j];
      if (s.value == kEmpty) break;
      size_t home = TupleHash{}(s.key) & mask_;
      // s may move to the hole if its home is not in (hole, j].
      bool in_range = hole <= j ? (hole < home && home <= j) : (hole < home || home <= j);
      if (!in_range) {
        slots_[hole] = s;
        hole = j;
      }
    }
    slots_[hole].value = kEmpty;
    --size_;
    return true;
  }

  void Clear() {
    if (slots_.size() > 64) {
      slots_ = std::vector<Slot>();
      mask_ = 0;
    } else {
      for (Slot& s : slots_) s.value = kEmpty;
    }
    size_ = 0;
  }

 private:
  struct Slot {
    Tuple key;
    uint32_t value = kEmpty;
  };

  void Grow() {
    size_t cap = slots_.empty() ? 16 : slots_.size() * 2;
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(cap, Slot{});
    mask_ = cap - 1;
    size_ = 0;
    for (const Slot& s : old) {
      if (s.value != kEmpty) Insert(s.key, s.value);
    }
  }

  std::vector<Slot> slots_;
  size_t mask_ = 0;
  size_t size_ = 0;
};

class TupleStore {
 public:
  static constexpr uint32_t kNil = 0xFFFFFFFFu;

  TupleStore() = default;
  TupleStore(const TupleStore&) = delete;
  TupleStore& operator=(const TupleStore&) = delete;
  TupleStore(TupleStore&&) = default;
  TupleStore& operator=(TupleStore&&) = default;

  void Configure(int arity, const std::set<uint8_t>& masks) {
    arity_ = arity;
    full_ = static_cast<uint8_t>((1u << arity) - 1);
    indexes_.clear();
    for (uint8_t m : masks) {
      Index ix;
      ix.mask = m;
      indexes_.push_back(std::move(ix));
    }
  }

  int arity() const { return arity_; }
  size_t size() const { return ids_.size(); }
  bool empty() const { return ids_.size() == 0; }
  bool Contains(const Tuple& t) const { return ids_.Find(t) != nullptr; }

  bool Insert(const Tuple& t) {
    uint32_t id = free_.empty() ? static_cast<uint32_t>(tuples_.size()) : free_.back();
    auto [slot, fresh] = ids_.Insert(t, id);
    if (!fresh) return false;
    if (!free_.empty()) {
      free_.pop_back();
      tuples_[id] = t;
      alive_[id] = 1;
    } else {
      tuples_.push_back(t);
      alive_.push_back(1);
      for (Index& ix : indexes_) ix.links.push_back({kNil, kNil});
    }
    for (Index& ix : indexes_) {
      auto [head, added] = ix.heads.Insert(Project(t, ix.mask), id);
      Link& l = ix.links[id];
      l.prev = kNil;
      if (added) {
        l.next = kNil;
      } else {
        l.next = *head;
        ix.links[*head].prev = id;
        *head = id;
      }
    }
    return true;
  }

  bool Erase(const Tuple& t) {
    uint32_t* slot = ids_.Find(t);
    if (!slot) return false;
    uint32_t id = *slot;
    ids_.Erase(t);
    for (Index& ix : indexes_) {
      Link& l = ix.links[id];
      if (l.next != kNil) ix.links[l.next].prev = l.prev;
      if (l.prev != kNil) {
        ix.links[l.prev].next = l.next;
      } else {
        Tuple key = Project(t, ix.mask);
        if (l.next == kNil) {
          ix.heads.Erase(key);
        } else {
          *ix.heads.Find(key) = l.next;
        }
      }
    }
    alive_[id] = 0;
    free_.push_back(id);
    return true;
  }

  void Clear() {
    if (tuples_.empty()) return;
    ids_.Clear();
    bool big = tuples_.size() > 64;
    if (big) {
      tuples_ = {};
      alive_ = {};
      free_ = {};
    } else {
      tuples_.clear();
      alive_.clear();
      free_.clear();
    }
    for (Index& ix : indexes_) {
      ix.heads.Clear();
      if (big) {
        ix.links = {};
      } else {
        ix.links.clear();
      }
    }
  }

  // Calls f(tuple) for each tuple matching `key` on the positions of `mask`;
  // stops and returns true as soon as f returns true. f must not modify the
  // store.
  template <class F>
  bool ForEach(uint8_t mask, const Tuple& key, F&& f) const {
    if (mask == 0) return ForAll(f);
    if (mask == full_) return Contains(key) && f(key);
    for (const Index& ix : indexes_) {
      if (ix.mask != mask) continue;
      const uint32_t* head = ix.heads.Find(Project(key, mask));
      if (!head) return false;
      for (uint32_t id = *head; id != kNil; id = ix.links[id].next) {
        if (f(tuples_[id])) return true;
      }
      return false;
    }
    // No index for this mask (explanations): scan and filter.
    return ForAll([&](const Tuple& t) {
      for (int k = 0; k < arity_; ++k) {
        if ((mask & (1u << k)) && t[k] != key[k]) return false;
      }
      return f(t);
    });
  }

  template <class F>
  bool ForAll(F&& f) const {
    for (size_t id = 0; id < tuples_.size(); ++id) {
      if (alive_[id] && f(tuples_[id])) return true;
    }
    return false;
  }

 private:
  struct Link {
    uint32_t next, prev;
  };
  struct Index {
    uint8_t mask = 0;
    FlatMap heads;
    std::vector<Link> links;  // per tuple id
  };

  static Tuple Project(const Tuple& t, uint8_t mask) {
    Tuple k;
    for (int i = 0; i < kMaxArity; ++i) {
      if (mask & (1u << i)) k[i] = t[i];
    }
    return k;
  }

  int arity_ = 0;
  uint8_t full_ = 0;
  FlatMap ids_;
  std::vector<Tuple> tuples_;
  std::vector<uint8_t> alive_;
  std::vector<uint32_t> free_;
  std::vector<Index> indexes_;
};

}  // namespace semap::rules::internal
