// SPDX-License-Identifier: Apache-2.0
// Taxonomy: declaration rules (duplicates, implicit parents, cycles) and the
// lazily rebuilt pre-order interval table behind IsA.
#include "core/world/taxonomy.h"

#include <utility>

namespace semap {

namespace {
std::string Quoted(const std::string& s) { return "\"" + s + "\""; }
}  // namespace

int Taxonomy::Insert(const std::string& name) {
  const int i = static_cast<int>(names_.size());
  names_.push_back(name);
  parent_.push_back(-1);
  declared_.push_back(false);
  index_of_.emplace(name, i);
  stale_ = true;
  return i;
}

int Taxonomy::EnsureClass(const std::string& name) {
  SEMAP_DEMAND(!name.empty());
  if (auto i = Find(name)) return *i;
  return Insert(name);
}

std::optional<int> Taxonomy::Find(const std::string& name) const {
  auto it = index_of_.find(name);
  if (it == index_of_.end()) return std::nullopt;
  return it->second;
}

Expected<void> Taxonomy::AddClass(const std::string& name,
                                  const std::string& parent) {
  const std::string location = "AddClass(" + Quoted(name) + ")";
  if (name.empty()) {
    return ErrorInfo{ErrorCode::kBadValue, location,
                     "a class name must not be empty"};
  }
  // -1 for "unknown" (or "no parent" for `up` when parent is empty).
  const int self = Find(name).value_or(-1);
  const int up = parent.empty() ? -1 : Find(parent).value_or(-1);
  if (self != -1 && declared_[self]) {
    const int old = parent_[self];
    const bool same = parent.empty() ? old == -1 : (up != -1 && old == up);
    if (same) return {};
    return ErrorInfo{
        ErrorCode::kDuplicateName, location,
        "class " + Quoted(name) + " is already declared with " +
            (old == -1 ? std::string("no parent")
                       : "parent " + Quoted(names_[old])) +
            "; cannot redeclare it with " +
            (parent.empty() ? std::string("no parent")
                            : "parent " + Quoted(parent))};
  }
  if (parent == name) {
    return ErrorInfo{ErrorCode::kCycle, location,
                     "class " + Quoted(name) + " cannot be its own parent"};
  }
  if (self != -1 && up != -1) {
    // An implicit class gets its parent now: refuse when the parent is
    // already below it.
    for (int a = up; a != -1; a = parent_[a]) {
      if (a == self) {
        return ErrorInfo{ErrorCode::kCycle, location,
                         "parent " + Quoted(parent) + " is a subclass of " +
                             Quoted(name) +
                             "; the hierarchy would contain a cycle"};
      }
    }
  }
  const int i = self != -1 ? self : Insert(name);
  int p = -1;
  if (!parent.empty()) p = up != -1 ? up : Insert(parent);
  parent_[i] = p;
  declared_[i] = true;
  stale_ = true;
  return {};
}

void Taxonomy::Rebuild() const {
  const int n = static_cast<int>(names_.size());
  std::vector<std::vector<int>> kids(n);
  std::vector<int> roots;
  for (int i = 0; i < n; ++i) {
    if (parent_[i] == -1) {
      roots.push_back(i);
    } else {
      kids[parent_[i]].push_back(i);
    }
  }
  enter_.assign(n, 0);
  leave_.assign(n, 0);
  order_.clear();
  order_.reserve(n);
  int clock = 0;
  // Iterative DFS: (class, next child position).
  std::vector<std::pair<int, size_t>> stack;
  for (int r : roots) {
    stack.push_back({r, 0});
    enter_[r] = clock++;
    order_.push_back(r);
    while (!stack.empty()) {
      auto& [c, next] = stack.back();
      if (next < kids[c].size()) {
        const int k = kids[c][next++];
        enter_[k] = clock++;
        order_.push_back(k);
        stack.push_back({k, 0});
      } else {
        leave_[c] = clock;
        stack.pop_back();
      }
    }
  }
  stale_ = false;
}

bool Taxonomy::IsA(int cls, int ancestor) const {
  SEMAP_DEMAND(cls >= 0 && cls < static_cast<int>(names_.size()));
  SEMAP_DEMAND(ancestor >= 0 && ancestor < static_cast<int>(names_.size()));
  if (stale_) Rebuild();
  return enter_[ancestor] <= enter_[cls] && enter_[cls] < leave_[ancestor];
}

bool Taxonomy::IsA(const std::string& cls, const std::string& ancestor) const {
  const auto c = Find(cls);
  const auto a = Find(ancestor);
  if (!c || !a) return false;
  return IsA(*c, *a);
}

std::vector<std::string> Taxonomy::Subclasses(const std::string& cls) const {
  std::vector<std::string> out;
  const auto c = Find(cls);
  if (!c) return out;
  if (stale_) Rebuild();
  for (int t = enter_[*c] + 1; t < leave_[*c]; ++t) {
    out.push_back(names_[order_[t]]);
  }
  return out;
}

std::optional<std::string> Taxonomy::parent(const std::string& cls) const {
  const auto c = Find(cls);
  if (!c || parent_[*c] == -1) return std::nullopt;
  return names_[parent_[*c]];
}

bool Taxonomy::is_declared(const std::string& cls) const {
  const auto c = Find(cls);
  return c && declared_[*c];
}

}  // namespace semap
