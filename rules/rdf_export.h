// SPDX-License-Identifier: Apache-2.0
// RDF export: the semantic map as an RDF graph in the semap vocabulary of
// docs/rdf.md — the taxonomy as OWL/RDFS classes, the instances (and the
// links of articulated ones) with their class, model and world pose, every
// maintained spec's facts as direct triples plus their GeoSPARQL or semap
// test property, fact nodes for measured values and labels, and derived
// facts. Written as Turtle or N-Triples, in a fixed order, so the same
// world gives the same bytes. The serialiser itself stays in the .cpp.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "incremental/engine.h"

namespace semap::rules {

/** The two syntaxes of the export. */
enum class RdfFormat { kTurtle, kNTriples };

/** "turtle" or "ntriples". */
const char* ToString(RdfFormat format);

/**
 * A fact the rules derived: binary rel(subject, object), or, when `object`
 * is empty, a derived class membership rel(subject) (`rel` is the class).
 */
struct DerivedFact {
  std::string rel;
  std::string subject;
  std::string object;

  friend bool operator==(const DerivedFact&, const DerivedFact&) = default;
};

/** Default base IRI of the export when none is given. */
inline constexpr const char* kDefaultRdfBase = "https://semap.dev/scene/scene";

/** The namespace IRI of semap's own terms (classes and properties). */
inline constexpr const char* kSemapNamespace = "https://semap.dev/ns#";

/** Where the scene's own terms go. */
struct RdfOptions {
  /**
   * Base IRI B of the scene: instances and links are `B#name`, taxonomy
   * classes `B/class#Name` and relation properties `B/rel#name` (names
   * percent-encoded, see RdfLocalName). A trailing `#` or `/` is dropped.
   */
  std::string base = kDefaultRdfBase;
};

/**
 * The IRI local part of a name: every byte other than A-Z, a-z, 0-9, `_` and
 * `-` becomes `%XX` (upper-case hex), so `kuka/link_7` is `kuka%2Flink_7`
 * and every name maps to a distinct, valid IRI.
 */
std::string RdfLocalName(const std::string& name);

/**
 * The base IRI of a scene file: `https://semap.dev/scene/<stem>`, the stem
 * (file name without directory and extension) percent-encoded.
 */
std::string DefaultRdfBase(const std::string& scene_path);

/**
 * Checks a base IRI: an absolute IRI (`scheme:` then at least one character)
 * with no space, control character, `<>"{}|\^` or backquote, and no `#`
 * except a trailing one.
 * @returns nothing when it is valid, else the sentence saying why not.
 */
std::optional<std::string> CheckRdfBase(const std::string& base);

/**
 * Writes the taxonomy, the instances, every spec's facts of `engine` and the
 * derived facts to `out` (vocabulary and order: docs/rdf.md).
 * @param derived facts derived by rules; unary ones become `rdf:type`, binary
 *   ones `rel:` triples. Subjects and objects name instances or links.
 * @throws Error kBadValue (invalid options.base, a derived fact with an empty
 *   relation or subject), kFileNotFound (`out` failed while writing), and
 *   kInvalidState when the serialiser refuses a statement (naming it).
 */
void WriteRdf(const incremental::Engine& engine,
              const std::vector<DerivedFact>& derived, RdfFormat format,
              std::ostream& out, const RdfOptions& options = {});

}  // namespace semap::rules
