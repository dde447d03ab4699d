// SPDX-License-Identifier: Apache-2.0
// Decoding a relation spec's test parameters from any document — scene
// files (YAML/JSON), update batches (JSON), command-line options, DDS query
// requests — by the test catalogue (core/spatial/test_catalogue.h): which
// keys a test takes and requires, their types, ranges and choices, with one
// set of messages for every reader. A reader only says how to read a
// number, a bool or a string at a key of its own document, and where that
// is; everything a parameter means is decided here.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"
#include "core/query/relation_spec.h"
#include "core/spatial/test_catalogue.h"

namespace semap {

/**
 * One mapping of a document (a spec, a query) as DecodeSpecParams reads it.
 * Keys may be dotted (`hysteresis.enter`) for values inside a sub-mapping.
 * A source reports type errors itself (and then returns any value);
 * Fail() may throw (scene files stop at the first error) or collect (update
 * batches report every error).
 */
class ParamSource {
 public:
  ParamSource() = default;
  ParamSource(const ParamSource&) = delete;
  ParamSource& operator=(const ParamSource&) = delete;
  virtual ~ParamSource() = default;

  virtual bool Has(std::string_view key) const = 0;
  /** Whether the value at `key` is a mapping. */
  virtual bool IsMap(std::string_view key) const = 0;
  /** Reports keys of the mapping at `key` that are not in `allowed`. */
  virtual void CheckKeys(std::string_view key,
                         std::initializer_list<std::string_view> allowed) = 0;
  /** A finite number (NaN and infinity: the source's kNotANumber). */
  virtual double Number(std::string_view key) = 0;
  virtual bool Bool(std::string_view key) = 0;
  virtual std::string Text(std::string_view key) = 0;
  /** Reports an error at `key` (empty: at the mapping itself). */
  virtual void Fail(ErrorCode code, std::string_view key,
                    const std::string& message) = 0;
};

/** The parts of a dotted key: `hysteresis.enter` -> {hysteresis, enter}. */
std::vector<std::string_view> SplitDottedKey(std::string_view key);

/**
 * Decodes every parameter of the catalogue that `src` has into `spec`
 * (spec->test must name a catalogue test): refuses a parameter the test
 * does not take (kBadValue), a missing required one (kMissingField), values
 * out of range and unknown choices (kBadValue). `allowed` limits the
 * parameters this document may carry at all (queries carry no hysteresis).
 */
void DecodeSpecParams(ParamSource& src, RelationSpecDesc* spec,
                      ParamSet allowed = ~ParamSet{0});

/** The keys a relation spec mapping may have: name, test, subject, object
 * and every parameter of the catalogue. */
const std::vector<std::string_view>& SpecKeys();

/** The message for a test name that is not in the catalogue. */
std::string UnknownTestMessage(const std::string& name);

/** The message for a geometry kind name that is not one. */
std::string UnknownKindMessage(const std::string& name);

/**
 * Checks a description against the catalogue as DecodeSpecParams would
 * (for descriptions built in code rather than read): test, parameters and
 * geometry kinds. @returns the errors, located at `where`.
 */
std::vector<ErrorInfo> CheckSpecDesc(const RelationSpecDesc& desc,
                                     const std::string& where);

/** The test parameters of a description, defaults filled in. */
TestParams ToTestParams(const RelationSpecDesc& desc);

}  // namespace semap
