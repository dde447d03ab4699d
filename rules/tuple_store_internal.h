// SPDX-License-Identifier: Apache-2.0
// TupleStore: a set of fixed-width tuples of encoded values with hash indexes
// on the bound-position masks the join plans use, so a lookup with some
// positions bound costs the size of its answer. Removal is O(indexes) through
// per-index back positions (swap-remove in the buckets).
#pragma once

#include <array>
#include <cstdint>
#include <set>
#include <unordered_map>
#include <vector>

#include "rules/program_internal.h"

namespace semap::rules::internal {

struct Tuple {
  std::array<Val, kMaxArity> v{};
  Val& operator[](int i) { return v[i]; }
  Val operator[](int i) const { return v[i]; }
  friend bool operator==(const Tuple&, const Tuple&) = default;
};

struct TupleHash {
  size_t operator()(const Tuple& t) const {
    uint64_t h = 0x9E3779B97F4A7C15ull;
    for (Val x : t.v) {
      h ^= x + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xBF58476D1CE4E5B9ull;
      h ^= h >> 31;
    }
    return static_cast<size_t>(h);
  }
};

class TupleStore {
 public:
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
  bool empty() const { return ids_.empty(); }
  bool Contains(const Tuple& t) const { return ids_.count(t) > 0; }

  bool Insert(const Tuple& t) {
    auto [it, fresh] = ids_.try_emplace(t, 0);
    if (!fresh) return false;
    uint32_t id;
    if (!free_.empty()) {
      id = free_.back();
      free_.pop_back();
      tuples_[id] = t;
    } else {
      id = static_cast<uint32_t>(tuples_.size());
      tuples_.push_back(t);
      for (Index& ix : indexes_) ix.pos.push_back(0);
    }
    it->second = id;
    for (Index& ix : indexes_) {
      auto& bucket = ix.buckets[Project(t, ix.mask)];
      ix.pos[id] = static_cast<uint32_t>(bucket.size());
      bucket.push_back(id);
    }
    return true;
  }

  bool Erase(const Tuple& t) {
    auto it = ids_.find(t);
    if (it == ids_.end()) return false;
    uint32_t id = it->second;
    ids_.erase(it);
    for (Index& ix : indexes_) {
      auto b = ix.buckets.find(Project(t, ix.mask));
      auto& bucket = b->second;
      uint32_t p = ix.pos[id];
      uint32_t last = bucket.back();
      bucket[p] = last;
      ix.pos[last] = p;
      bucket.pop_back();
      if (bucket.empty()) ix.buckets.erase(b);
    }
    free_.push_back(id);
    return true;
  }

  void Clear() {
    if (ids_.empty() && tuples_.empty()) return;
    if (ids_.bucket_count() > 64) {
      ids_ = {};
    } else {
      ids_.clear();
    }
    tuples_.clear();
    free_.clear();
    for (Index& ix : indexes_) {
      if (ix.buckets.bucket_count() > 64) {
        ix.buckets = {};
      } else {
        ix.buckets.clear();
      }
      ix.pos.clear();
    }
  }

  // Calls f(tuple) for each tuple matching `key` on the positions of `mask`;
  // stops and returns true as soon as f returns true.
  template <class F>
  bool ForEach(uint8_t mask, const Tuple& key, F&& f) const {
    if (mask == 0) return ForAll(f);
    if (mask == full_) {
      auto it = ids_.find(key);
      return it != ids_.end() && f(it->first);
    }
    for (const Index& ix : indexes_) {
      if (ix.mask != mask) continue;
      auto b = ix.buckets.find(Project(key, mask));
      if (b == ix.buckets.end()) return false;
      for (size_t i = 0; i < b->second.size(); ++i) {
        if (f(tuples_[b->second[i]])) return true;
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
    for (const auto& [t, id] : ids_) {
      if (f(t)) return true;
    }
    return false;
  }

 private:
  struct Index {
    uint8_t mask = 0;
    std::unordered_map<Tuple, std::vector<uint32_t>, TupleHash> buckets;
    std::vector<uint32_t> pos;  // per tuple id: place in its bucket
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
  std::unordered_map<Tuple, uint32_t, TupleHash> ids_;
  std::vector<Tuple> tuples_;
  std::vector<uint32_t> free_;
  std::vector<Index> indexes_;
};

}  // namespace semap::rules::internal
