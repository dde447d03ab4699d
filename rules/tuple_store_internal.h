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
    return ((a.v[0] ^ b.v[0]) | (a.v[1] ^ b.v[1]) | (a.v[2] ^ b.v[2]) |
            (a.v[3] ^ b.v[3])) == 0;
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

// A set of tuple ids keyed by a hash of something the caller derives from
// the id (the tuple, or its projection on an index's positions): 8-byte
// slots (id, low 32 bits of the hash), linear probing, backward-shift
// deletion. The caller's `eq(id)` decides whether a slot is the one sought.
class IdTable {
 public:
  static constexpr uint32_t kEmpty = 0xFFFFFFFFu;

  IdTable() = default;
  IdTable(const IdTable&) = default;
  IdTable& operator=(const IdTable&) = default;
  IdTable(IdTable&&) = default;
  IdTable& operator=(IdTable&&) = default;

  size_t size() const { return size_; }

  template <class Eq>
  uint32_t* FindSlot(uint64_t h, Eq&& eq) {
    if (size_ == 0) return nullptr;
    uint32_t tag = static_cast<uint32_t>(h);
    size_t i = tag & mask_;
    while (true) {
      Slot& s = slots_[i];
      if (s.id == kEmpty) return nullptr;
      if (s.tag == tag && eq(s.id)) return &s.id;
      i = (i + 1) & mask_;
    }
  }
  template <class Eq>
  uint32_t Find(uint64_t h, Eq&& eq) const {
    uint32_t* s = const_cast<IdTable*>(this)->FindSlot(h, eq);
    return s ? *s : kEmpty;
  }

  // @pre no entry for this key.
  void InsertNew(uint64_t h, uint32_t id) {
    if ((size_ + 1) * 2 > slots_.size()) Grow();
    Place(static_cast<uint32_t>(h), id);
    ++size_;
  }

  template <class Eq>
  bool Erase(uint64_t h, Eq&& eq) {
    uint32_t* found = FindSlot(h, eq);
    if (!found) return false;
    size_t hole =
        static_cast<size_t>(reinterpret_cast<Slot*>(found) - slots_.data());
    size_t j = hole;
    while (true) {
      j = (j + 1) & mask_;
      Slot& s = slots_[j];
      if (s.id == kEmpty) break;
      size_t home = s.tag & mask_;
      bool in_range =
          hole <= j ? (hole < home && home <= j) : (hole < home || home <= j);
      if (!in_range) {
        slots_[hole] = s;
        hole = j;
      }
    }
    slots_[hole].id = kEmpty;
    --size_;
    return true;
  }

  void Clear() {
    if (slots_.size() > 64) {
      slots_ = std::vector<Slot>();
      mask_ = 0;
    } else {
      for (Slot& s : slots_) s.id = kEmpty;
    }
    size_ = 0;
  }

 private:
  struct Slot {
    uint32_t id = kEmpty;
    uint32_t tag = 0;
  };
  static_assert(sizeof(Slot) == 8);

  void Place(uint32_t tag, uint32_t id) {
    size_t i = tag & mask_;
    while (slots_[i].id != kEmpty) i = (i + 1) & mask_;
    slots_[i].id = id;
    slots_[i].tag = tag;
  }

  void Grow() {
    size_t cap = slots_.empty() ? 16 : slots_.size() * 2;
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(cap, Slot{});
    mask_ = cap - 1;
    for (const Slot& s : old) {
      if (s.id != kEmpty) Place(s.tag, s.id);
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
  bool Contains(const Tuple& t) const { return FindId(t) != kNil; }

  bool Insert(const Tuple& t) {
    uint64_t h = TupleHash{}(t);
    if (ids_.Find(h, [&](uint32_t id) { return tuples_[id] == t; }) != kNil)
      return false;
    uint32_t id;
    if (!free_.empty()) {
      id = free_.back();
      free_.pop_back();
      tuples_[id] = t;
      alive_[id] = 1;
    } else {
      id = static_cast<uint32_t>(tuples_.size());
      tuples_.push_back(t);
      alive_.push_back(1);
      for (Index& ix : indexes_) ix.links.push_back({kNil, kNil});
    }
    ids_.InsertNew(h, id);
    for (Index& ix : indexes_) {
      Tuple key = Project(t, ix.mask);
      uint64_t kh = TupleHash{}(key);
      uint32_t* head = ix.heads.FindSlot(
          kh, [&](uint32_t o) { return Project(tuples_[o], ix.mask) == key; });
      Link& l = ix.links[id];
      l.prev = kNil;
      if (!head) {
        l.next = kNil;
        ix.heads.InsertNew(kh, id);
      } else {
        l.next = *head;
        ix.links[*head].prev = id;
        *head = id;
      }
    }
    return true;
  }

  bool Erase(const Tuple& t) {
    uint64_t h = TupleHash{}(t);
    auto same = [&](uint32_t id) { return tuples_[id] == t; };
    uint32_t id = ids_.Find(h, same);
    if (id == kNil) return false;
    for (Index& ix : indexes_) {
      Link& l = ix.links[id];
      if (l.next != kNil) ix.links[l.next].prev = l.prev;
      if (l.prev != kNil) {
        ix.links[l.prev].next = l.next;
      } else {
        Tuple key = Project(t, ix.mask);
        uint64_t kh = TupleHash{}(key);
        auto is_key = [&](uint32_t o) {
          return Project(tuples_[o], ix.mask) == key;
        };
        if (l.next == kNil) {
          ix.heads.Erase(kh, is_key);
        } else {
          *ix.heads.FindSlot(kh, is_key) = l.next;
        }
      }
    }
    ids_.Erase(h, same);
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
      Tuple k = Project(key, mask);
      uint32_t head = ix.heads.Find(TupleHash{}(k), [&](uint32_t o) {
        return Project(tuples_[o], mask) == k;
      });
      for (uint32_t id = head; id != kNil; id = ix.links[id].next) {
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
  uint32_t FindId(const Tuple& t) const {
    return ids_.Find(TupleHash{}(t),
                     [&](uint32_t id) { return tuples_[id] == t; });
  }

  struct Index {
    uint8_t mask = 0;
    IdTable heads;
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
  IdTable ids_;
  std::vector<Tuple> tuples_;
  std::vector<uint8_t> alive_;
  std::vector<uint32_t> free_;
  std::vector<Index> indexes_;
};

}  // namespace semap::rules::internal
