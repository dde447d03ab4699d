// SPDX-License-Identifier: Apache-2.0
// One way to ask a query: a query as the text options a user writes —
// `semap query`'s command line, a DDS QueryRequest, a Python call — parsed
// against a world into a pair Query or a nearest query, with one set of
// error messages. Selectors resolve as `Mug` (a class), `mug_3` (an instance, which wins over
// a class of that name), `mug_3,mug_4` (instances) and `*` (every
// instance). Test parameters are read through the test catalogue.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/query/query.h"
#include "core/world/world.h"

namespace semap {

/** A query as text; empty strings are options not given. */
struct QueryOptions {
  std::string test;
  std::string subject;
  std::string object;
  std::string subject_geometry;
  std::string object_geometry;
  std::string geometry;  // both sides, unless a side names its own
  std::string range;
  std::string gap;
  std::string mode;
  std::string model;
  std::string scale;
  std::string frame;
  bool per_link = false;
  std::string sort;
  std::string min;
  std::string max;
  std::string limit;
  std::string nearest_to;  // a frame or instance name, or `x,y,z`
  std::string k;

  friend bool operator==(const QueryOptions&, const QueryOptions&) = default;
};

/** How errors name an option: `--subject-geometry` (command line) or
 * `subject_geometry` (fields of a request). */
enum class OptionNames { kCommandLine, kFields };

/** The nearest parties to an anchor, or those within a range of it. */
struct NearestQuery {
  Selector subject;
  Anchor anchor = Vec3::Zero();
  std::optional<double> range;  // within range (at most k when k is set)
  std::optional<size_t> k;      // without range: default 1
};

using ParsedQuery = std::variant<Query, NearestQuery>;

/**
 * Parses the options against the world: --nearest-to makes a NearestQuery,
 * otherwise a pair Query.
 * @throws Error kBadValue (bad number, unknown test, kind or choice, an
 *   option the test does not take or the query kind does not use),
 *   kMissingField (required option), kUnknownClass, kUnknownInstance,
 *   kUnknownFrame; located at the option's name.
 */
ParsedQuery ParseQueryOptions(const World& world, const QueryOptions& options,
                              OptionNames names);

/**
 * One side: a class, an instance, `a,b,...` or `*`.
 * @throws Error as ParseQueryOptions, located at `option`.
 */
Selector ResolveSide(const World& world, const std::string& option,
                     const std::string& text);

/** Runs a nearest query. */
std::vector<Neighbor> RunNearest(const World& world, const NearestQuery& q);

/** `{"name":"chair_1","distance":0.42}`, without a newline. */
std::string FormatNeighborLine(const std::string& name, double distance);

}  // namespace semap
