// SPDX-License-Identifier: Apache-2.0
// The RDF export through serd's streaming writer: a small triple writer that
// owns the SerdEnv/SerdWriter pair, drops repeated triples and turns serd's
// and the stream's failures into Errors, and the walk over the taxonomy, the
// specs, the instances, the facts and the derived facts in the order
// docs/rdf.md gives.
#include "rules/rdf_export.h"

#include <serd/serd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <unordered_set>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "core/common/pose.h"
#include "core/spatial/test_catalogue.h"

namespace semap::rules {
namespace {

constexpr const char* kRdf = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
constexpr const char* kRdfs = "http://www.w3.org/2000/01/rdf-schema#";
constexpr const char* kOwl = "http://www.w3.org/2002/07/owl#";
constexpr const char* kXsd = "http://www.w3.org/2001/XMLSchema#";
constexpr const char* kGeo = "http://www.opengis.net/ont/geosparql#";

std::string Rdf(const char* local) {
  return std::string(kRdf) + local;
}
std::string Rdfs(const char* local) {
  return std::string(kRdfs) + local;
}
std::string Owl(const char* local) {
  return std::string(kOwl) + local;
}
std::string Xsd(const char* local) {
  return std::string(kXsd) + local;
}
std::string Geo(const std::string& local) {
  return kGeo + local;
}
std::string Semap(const std::string& local) {
  return kSemapNamespace + local;
}

// One RDF term.
struct Term {
  enum class Kind { kIri, kBlank, kLiteral };
  Kind kind = Kind::kIri;
  std::string text;      // IRI, blank node label or lexical form
  std::string datatype;  // literals: datatype IRI, empty for xsd:string
};

Term Iri(std::string iri) {
  return {Term::Kind::kIri, std::move(iri), {}};
}
Term Blank(std::string label) {
  return {Term::Kind::kBlank, std::move(label), {}};
}
Term Text(std::string text) {
  return {Term::Kind::kLiteral, std::move(text), {}};
}
Term Boolean(bool b) {
  return {Term::Kind::kLiteral, b ? "true" : "false", Xsd("boolean")};
}

// The xsd:double lexical form that reads back as the same double: the
// shortest round-trip digits, INF/-INF/NaN for the special values.
std::string DoubleLexical(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "INF" : "-INF";
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  SEMAP_DEMAND(ec == std::errc());
  return std::string(buf, ptr);
}
Term Double(double v) {
  return {Term::Kind::kLiteral, DoubleLexical(v), Xsd("double")};
}

// The prefixes of the Turtle output, in the order they are declared.
struct Namespaces {
  std::string instance;  // B#
  std::string cls;       // B/class#
  std::string rel;       // B/rel#
};

Namespaces MakeNamespaces(const std::string& base) {
  if (const auto why = CheckRdfBase(base)) {
    throw Error(ErrorCode::kBadValue, "RDF base", *why);
  }
  std::string b = base;
  while (!b.empty() && (b.back() == '#' || b.back() == '/')) b.pop_back();
  return {b + "#", b + "/class#", b + "/rel#"};
}

// serd's sink: appends to the std::ostream.
size_t StreamSink(const void* buf, size_t len, void* stream) {
  auto* out = static_cast<std::ostream*>(stream);
  out->write(static_cast<const char*>(buf), static_cast<std::streamsize>(len));
  return out->good() ? len : 0;
}

// serd's error sink: keeps the first message for the Error we throw.
SerdStatus KeepError(void* handle, const SerdError* error) {
  auto* message = static_cast<std::string*>(handle);
  if (message->empty() && error != nullptr && error->fmt != nullptr) {
    char buf[512];
    va_list args;
    va_copy(args, *error->args);
    std::vsnprintf(buf, sizeof buf, error->fmt, args);
    va_end(args);
    *message = buf;
    while (!message->empty() && message->back() == '\n') message->pop_back();
  }
  return SERD_SUCCESS;
}

// Streams triples through one SerdWriter. Triples that two sources may give
// go through WriteOnce, so the N-Triples line count is the graph's size.
class TripleWriter {
 public:
  TripleWriter(const TripleWriter&) = delete;
  TripleWriter& operator=(const TripleWriter&) = delete;
  TripleWriter(TripleWriter&&) = delete;
  TripleWriter& operator=(TripleWriter&&) = delete;

  TripleWriter(RdfFormat format, std::ostream& out,
               const std::vector<std::pair<std::string, std::string>>& prefixes)
      : out_(&out) {
    env_ = serd_env_new(nullptr);
    const bool turtle = format == RdfFormat::kTurtle;
    const auto style =
        turtle
            ? static_cast<SerdStyle>(SERD_STYLE_ABBREVIATED | SERD_STYLE_CURIED)
            : SERD_STYLE_ASCII;
    writer_ = serd_writer_new(turtle ? SERD_TURTLE : SERD_NTRIPLES, style, env_,
                              nullptr, StreamSink, out_);
    serd_writer_set_error_sink(writer_, KeepError, &serd_message_);
    for (const auto& [name, iri] : prefixes) {
      const SerdNode n = Node(SERD_LITERAL, name);
      const SerdNode u = Node(SERD_URI, iri);
      serd_env_set_prefix(env_, &n, &u);
      if (turtle) {
        Check(serd_writer_set_prefix(writer_, &n, &u), "@prefix " + name);
        prefixes_.emplace_back(name, iri);
      }
    }
    // Longest namespace first, so B/rel# wins over B# where both match.
    std::stable_sort(prefixes_.begin(), prefixes_.end(),
                     [](const auto& a, const auto& b) {
                       return a.second.size() > b.second.size();
                     });
  }

  ~TripleWriter() {
    serd_writer_free(writer_);
    serd_env_free(env_);
  }

  // Writes a triple that cannot repeat (one source gives it).
  void Write(const Term& s, const std::string& p, const Term& o) {
    const SerdNode sn = Node(s, &curie_[0]);
    const Term predicate = Iri(p);  // outlives the node pointing into it
    const SerdNode pn = Node(predicate, &curie_[1]);
    const SerdNode on = Node(o, &curie_[2]);
    const SerdNode dt = Node(SERD_URI, o.datatype);
    Check(serd_writer_write_statement(writer_, 0, nullptr, &sn, &pn, &on,
                                      o.datatype.empty() ? nullptr : &dt,
                                      nullptr),
          "<" + s.text + "> <" + p + "> " + o.text);
    ++count_;
  }

  // Writes a triple that two sources may give (the same GeoSPARQL pair from
  // two specs, a derived class the model already has) once. Only these are
  // remembered, so memory grows with the facts, not with the whole graph.
  void WriteOnce(const Term& s, const std::string& p, const Term& o) {
    std::string key;
    key.reserve(s.text.size() + p.size() + o.text.size() + 3);
    key.append(s.text).append(1, '\0').append(p).append(1, '\0');
    key.append(o.text);
    if (seen_.insert(std::move(key)).second) Write(s, p, o);
  }

  void Finish() {
    Check(serd_writer_finish(writer_), "end of document");
    out_->flush();
    if (!out_->good()) {
      throw Error(ErrorCode::kFileNotFound, "RDF output",
                  "cannot write the RDF document");
    }
  }

  size_t count() const { return count_; }

 private:
  static SerdNode Node(SerdType type, const std::string& text) {
    return serd_node_from_string(
        type, reinterpret_cast<const uint8_t*>(text.c_str()));
  }
  // Whether `local` can follow `prefix:` in Turtle as it is: letters,
  // digits, `_` and `-`, not `-` first. Names with `%XX` stay full IRIs
  // (serd would write `\%`, which not every Turtle reader takes).
  static bool IsPrefixedLocal(std::string_view local) {
    if (local.empty() || local.front() == '-') return false;
    return std::all_of(local.begin(), local.end(), [](char ch) {
      const unsigned char c = static_cast<unsigned char>(ch);
      return c < 0x80 && (std::isalnum(c) || c == '_' || c == '-');
    });
  }

  // An IRI as a prefixed name when one of the Turtle prefixes covers it
  // (serd itself abbreviates only plain alphanumeric local names), else as
  // an IRI. `storage` keeps the prefixed name alive for the call.
  SerdNode Node(const Term& t, std::string* storage) const {
    // serd writes rdf:type as `a` only when given the IRI.
    if (t.kind == Term::Kind::kIri && t.text != Rdf("type")) {
      for (const auto& [name, ns] : prefixes_) {
        if (t.text.size() > ns.size() &&
            t.text.compare(0, ns.size(), ns) == 0 &&
            IsPrefixedLocal(std::string_view(t.text).substr(ns.size()))) {
          *storage = name + ":" + t.text.substr(ns.size());
          return Node(SERD_CURIE, *storage);
        }
      }
    }
    return Node(t);
  }

  static SerdNode Node(const Term& t) {
    switch (t.kind) {
      case Term::Kind::kIri:
        return Node(SERD_URI, t.text);
      case Term::Kind::kBlank:
        return Node(SERD_BLANK, t.text);
      case Term::Kind::kLiteral:
        return Node(SERD_LITERAL, t.text);
    }
    SEMAP_DEMAND(false);
    return SERD_NODE_NULL;
  }

  void Check(SerdStatus status, const std::string& what) {
    if (!out_->good()) {
      throw Error(ErrorCode::kFileNotFound, "RDF output",
                  "cannot write the RDF document");
    }
    if (status != SERD_SUCCESS || !serd_message_.empty()) {
      throw Error(ErrorCode::kInvalidState, "RDF output",
                  "the serialiser refused " + what + ": " +
                      (serd_message_.empty()
                           ? std::string(reinterpret_cast<const char*>(
                                 serd_strerror(status)))
                           : serd_message_));
    }
  }

  std::ostream* out_;
  SerdEnv* env_ = nullptr;
  SerdWriter* writer_ = nullptr;
  std::string serd_message_;
  std::vector<std::pair<std::string, std::string>> prefixes_;  // Turtle only
  std::string curie_[3];  // prefixed names of the statement being written
  std::unordered_set<std::string> seen_;  // triples written by WriteOnce
  size_t count_ = 0;
};

// camelCase of a snake_case test name: in_front_of -> inFrontOf.
std::string CamelCase(const std::string& snake) {
  std::string out;
  bool upper = false;
  for (char c : snake) {
    if (c == '_') {
      upper = true;
      continue;
    }
    out += upper
               ? static_cast<char>(std::toupper(static_cast<unsigned char>(c)))
               : c;
    upper = false;
  }
  return out;
}

// The property a spec's facts also hold as, whatever the spec is called:
// GeoSPARQL's simple-features relations for the topological tests, semap's
// terms for the others (docs/rdf.md, "Test properties").
std::string TestProperty(const RelationSpec& spec) {
  const bool strict = spec.params.mode == Mode::kStrict;
  switch (spec.test) {
    case TestKind::kInside:
    case TestKind::kIn:
      // Relaxed inside is "inside or intersecting", which is intersecting.
      return strict ? Geo("sfWithin") : Geo("sfIntersects");
    case TestKind::kContains:
      return strict ? Geo("sfContains") : Geo("sfIntersects");
    case TestKind::kIntersects:
      return Geo("sfIntersects");
    case TestKind::kTouches:
      return Geo("sfTouches");
    case TestKind::kEquals:
      return Geo("sfEquals");
    default:
      return Semap(CamelCase(ToString(spec.test)));
  }
}

// The property that says which calculus relation holds: geo:rcc8po for an
// RCC8 fact labelled po, semap:rcc5pp for RCC5; none for the other tests.
std::optional<std::string> LabelProperty(const RelationSpec& spec,
                                         const std::string& label) {
  if (label.empty()) return std::nullopt;
  if (spec.test == TestKind::kRcc8) return Geo("rcc8" + label);
  if (spec.test == TestKind::kRcc5) return Semap("rcc5" + label);
  return std::nullopt;
}

// Pose triples of a frame: its parent frame's name and its world pose.
void WritePose(TripleWriter& w, const Term& node, const FrameTree& frames,
               FrameId frame) {
  const Transform& X_WF = frames.world_pose(frame);
  Eigen::Quaterniond q(X_WF.rotation());
  q.normalize();
  // q and -q are one rotation; the export writes the one with w >= 0.
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const auto zero = [](double v) { return v == 0.0 ? 0.0 : v; };  // no -0
  if (!frames.is_root(frame)) {
    w.Write(node, Semap("parentFrame"),
            Text(frames.name(frames.parent(frame))));
  }
  const Vec3 p = X_WF.translation();
  w.Write(node, Semap("x"), Double(zero(p.x())));
  w.Write(node, Semap("y"), Double(zero(p.y())));
  w.Write(node, Semap("z"), Double(zero(p.z())));
  w.Write(node, Semap("qx"), Double(zero(q.x())));
  w.Write(node, Semap("qy"), Double(zero(q.y())));
  w.Write(node, Semap("qz"), Double(zero(q.z())));
  w.Write(node, Semap("qw"), Double(zero(q.w())));
}

// The spec's side as triples on the spec's property: subjectClass or
// subjectInstance, subjectGeometry and subjectPerLink.
void WriteSide(TripleWriter& w, const Term& prop, const Namespaces& ns,
               const std::string& side, const Selector& sel) {
  if (!sel.class_name.empty()) {
    w.Write(prop, Semap(side + "Class"),
            Iri(ns.cls + RdfLocalName(sel.class_name)));
  }
  std::vector<std::string> names = sel.names;
  std::sort(names.begin(), names.end());
  for (const std::string& n : names) {
    w.Write(prop, Semap(side + "Instance"), Iri(ns.instance + RdfLocalName(n)));
  }
  w.Write(prop, Semap(side + "Geometry"), Text(ToString(sel.geometry)));
  if (sel.per_link) w.Write(prop, Semap(side + "PerLink"), Boolean(true));
}

void WriteSpecDescription(TripleWriter& w, const Namespaces& ns,
                          const RelationSpec& spec) {
  const Term prop = Iri(ns.rel + RdfLocalName(spec.name));
  w.Write(prop, Rdf("type"), Iri(Owl("ObjectProperty")));
  w.Write(prop, Rdf("type"), Iri(Semap("RelationSpec")));
  w.Write(prop, Rdfs("label"), Text(spec.name));
  w.Write(prop, Rdfs("subPropertyOf"), Iri(TestProperty(spec)));
  w.Write(prop, Semap("test"), Text(ToString(spec.test)));
  WriteSide(w, prop, ns, "subject", spec.subject);
  WriteSide(w, prop, ns, "object", spec.object);
  const TestParams& p = spec.params;
  if (p.range) w.Write(prop, Semap("range"), Double(*p.range));
  if (Takes(spec.test, Param::kGap)) w.Write(prop, Semap("gap"), Double(p.gap));
  if (Takes(spec.test, Param::kMode)) {
    w.Write(prop, Semap("mode"), Text(ToString(p.mode)));
  }
  if (Takes(spec.test, Param::kModel)) {
    w.Write(prop, Semap("directionModel"), Text(ToString(p.model)));
  }
  if (Takes(spec.test, Param::kScale)) {
    w.Write(prop, Semap("scale"), Double(p.scale));
  }
  if (Takes(spec.test, Param::kFrame)) {
    w.Write(prop, Semap("frame"), Text(ToString(p.frame)));
  }
}

void WriteTaxonomy(TripleWriter& w, const Namespaces& ns,
                   const Taxonomy& taxonomy,
                   const std::set<std::string>& derived_classes) {
  std::set<std::string> classes(taxonomy.classes().begin(),
                                taxonomy.classes().end());
  classes.insert(derived_classes.begin(), derived_classes.end());
  for (const std::string& c : classes) {
    const Term node = Iri(ns.cls + RdfLocalName(c));
    w.Write(node, Rdf("type"), Iri(Owl("Class")));
    w.Write(node, Rdf("type"), Iri(Rdfs("Class")));
    w.Write(node, Rdfs("label"), Text(c));
    if (const auto parent = taxonomy.parent(c)) {
      w.Write(node, Rdfs("subClassOf"), Iri(ns.cls + RdfLocalName(*parent)));
    }
  }
}

void WriteInstances(TripleWriter& w, const Namespaces& ns, const World& world) {
  std::vector<std::pair<std::string, InstanceId>> sorted;
  sorted.reserve(world.num_instances());
  for (InstanceId id : world.instances()) {
    sorted.emplace_back(world.instance(id).name(), id);
  }
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  const FrameTree& frames = world.frame_tree();
  for (const auto& [name, id] : sorted) {
    const Instance& inst = world.instance(id);
    const Model& model = world.model(inst.model());
    const Term node = Iri(ns.instance + RdfLocalName(name));
    if (!model.class_name.empty()) {
      w.WriteOnce(node, Rdf("type"),
                  Iri(ns.cls + RdfLocalName(model.class_name)));
    }
    w.Write(node, Rdf("type"), Iri(Semap("Instance")));
    w.Write(node, Semap("name"), Text(name));
    w.Write(node, Semap("model"), Text(model.name));
    WritePose(w, node, frames, inst.frame());
    if (inst.link_frames().empty()) continue;
    // Links of articulated and composite objects: the parties of per-link
    // specs, named as PartyName names them.
    std::vector<std::pair<std::string, int>> links;
    for (size_t l = 0; l < model.links.size(); ++l) {
      links.emplace_back(model.links[l].name, static_cast<int>(l));
    }
    std::sort(links.begin(), links.end());
    for (const auto& [link_name, l] : links) {
      const std::string party = name + "/" + link_name;
      const Term link = Iri(ns.instance + RdfLocalName(party));
      w.Write(link, Rdf("type"), Iri(Semap("Link")));
      w.Write(link, Semap("name"), Text(party));
      w.Write(link, Semap("linkName"), Text(link_name));
      w.Write(link, Semap("linkOf"), node);
      WritePose(w, link, frames, inst.link_frame(l));
    }
  }
}

void WriteFacts(TripleWriter& w, const Namespaces& ns,
                const incremental::Engine& engine,
                const std::vector<std::string>& spec_names,
                size_t* fact_nodes) {
  const World& world = engine.world();
  for (const std::string& name : spec_names) {
    const RelationSpec* spec = engine.FindSpec(name);
    SEMAP_DEMAND(spec != nullptr);
    const std::string rel = ns.rel + RdfLocalName(name);
    const std::string test_prop = TestProperty(*spec);
    const std::vector<PairFact> facts = engine.Facts(name).value();
    std::vector<std::pair<Term, Term>> parties;
    parties.reserve(facts.size());
    // The pairs first, so that Turtle groups each subject's objects ...
    for (const PairFact& fact : facts) {
      const Term s =
          Iri(ns.instance + RdfLocalName(PartyName(world, fact.subject)));
      const Term o =
          Iri(ns.instance + RdfLocalName(PartyName(world, fact.object)));
      w.Write(s, rel, o);
      w.WriteOnce(s, test_prop, o);
      if (const auto label_prop = LabelProperty(*spec, fact.label)) {
        w.WriteOnce(s, *label_prop, o);
      }
      parties.emplace_back(s, o);
    }
    // ... then the nodes of the facts that carry a value or a label.
    for (size_t i = 0; i < facts.size(); ++i) {
      const PairFact& fact = facts[i];
      if (!fact.value && fact.label.empty()) continue;
      const Term node = Blank("fact" + std::to_string(++*fact_nodes));
      w.Write(node, Rdf("type"), Iri(Semap("Fact")));
      w.Write(node, Semap("relation"), Iri(rel));
      w.Write(node, Semap("subject"), parties[i].first);
      w.Write(node, Semap("object"), parties[i].second);
      if (fact.value) w.Write(node, Semap("value"), Double(*fact.value));
      if (!fact.label.empty()) w.Write(node, Semap("label"), Text(fact.label));
      w.Write(node, Semap("test"), Text(ToString(spec->test)));
      w.Write(node, Semap("subjectGeometry"),
              Text(ToString(spec->subject.geometry)));
      w.Write(node, Semap("objectGeometry"),
              Text(ToString(spec->object.geometry)));
    }
  }
}

}  // namespace

const char* ToString(RdfFormat format) {
  return format == RdfFormat::kTurtle ? "turtle" : "ntriples";
}

std::string RdfLocalName(const std::string& name) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  out.reserve(name.size());
  for (unsigned char c : name) {
    if (std::isalnum(c) && c < 0x80) {
      out += static_cast<char>(c);
    } else if (c == '_' || c == '-') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    }
  }
  return out;
}

std::string DefaultRdfBase(const std::string& scene_path) {
  std::string stem = scene_path;
  const size_t slash = stem.find_last_of('/');
  if (slash != std::string::npos) stem = stem.substr(slash + 1);
  const size_t dot = stem.find_last_of('.');
  if (dot != std::string::npos && dot > 0) stem = stem.substr(0, dot);
  if (stem.empty()) stem = "scene";
  return "https://semap.dev/scene/" + RdfLocalName(stem);
}

std::optional<std::string> CheckRdfBase(const std::string& base) {
  const size_t colon = base.find(':');
  const auto scheme_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '+' ||
           c == '-' || c == '.';
  };
  if (colon == std::string::npos || colon == 0 ||
      !std::isalpha(static_cast<unsigned char>(base[0])) ||
      !std::all_of(base.begin(), base.begin() + colon, scheme_char) ||
      colon + 1 == base.size()) {
    return "base IRI \"" + base +
           "\" is not an absolute IRI (scheme:rest, e.g. "
           "https://example.org/lab)";
  }
  for (size_t i = 0; i < base.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(base[i]);
    if (c <= 0x20 || c == 0x7f ||
        std::string_view("<>\"{}|\\^`").find(c) != std::string_view::npos) {
      return "base IRI \"" + base +
             "\" has a character not allowed in an "
             "IRI at offset " +
             std::to_string(i);
    }
    if (c == '#' && i + 1 != base.size()) {
      return "base IRI \"" + base +
             "\" has a fragment (only a trailing # "
             "is allowed)";
    }
  }
  return std::nullopt;
}

void WriteRdf(const incremental::Engine& engine,
              const std::vector<DerivedFact>& derived, RdfFormat format,
              std::ostream& out, const RdfOptions& options) {
  const Namespaces ns = MakeNamespaces(options.base);
  for (size_t i = 0; i < derived.size(); ++i) {
    if (derived[i].rel.empty() || derived[i].subject.empty()) {
      throw Error(ErrorCode::kBadValue, "derived fact " + std::to_string(i + 1),
                  "a derived fact needs a relation and a subject (got rel \"" +
                      derived[i].rel + "\", subject \"" + derived[i].subject +
                      "\")");
    }
  }
  std::vector<DerivedFact> sorted_derived = derived;
  std::sort(sorted_derived.begin(), sorted_derived.end(),
            [](const DerivedFact& a, const DerivedFact& b) {
              return std::tie(a.rel, a.subject, a.object) <
                     std::tie(b.rel, b.subject, b.object);
            });
  std::set<std::string> derived_classes, derived_relations;
  for (const DerivedFact& f : sorted_derived) {
    (f.object.empty() ? derived_classes : derived_relations).insert(f.rel);
  }
  std::vector<std::string> spec_names = engine.spec_names();
  std::sort(spec_names.begin(), spec_names.end());
  for (const std::string& name : spec_names) derived_relations.erase(name);

  TripleWriter w(format, out,
                 {{"rdf", kRdf},
                  {"rdfs", kRdfs},
                  {"owl", kOwl},
                  {"xsd", kXsd},
                  {"geo", kGeo},
                  {"semap", kSemapNamespace},
                  {"cls", ns.cls},
                  {"rel", ns.rel},
                  {"inst", ns.instance}});
  const World& world = engine.world();
  // 1. The taxonomy (and classes only rules derive).
  WriteTaxonomy(w, ns, world.taxonomy(), derived_classes);
  // 2. The relation properties: maintained specs, then derived relations.
  for (const std::string& name : spec_names) {
    WriteSpecDescription(w, ns, *engine.FindSpec(name));
  }
  for (const std::string& name : derived_relations) {
    const Term prop = Iri(ns.rel + RdfLocalName(name));
    w.Write(prop, Rdf("type"), Iri(Owl("ObjectProperty")));
    w.Write(prop, Rdf("type"), Iri(Semap("DerivedRelation")));
    w.Write(prop, Rdfs("label"), Text(name));
  }
  // 3. Instances and their links.
  WriteInstances(w, ns, world);
  // 4. The facts of every spec.
  size_t fact_nodes = 0;
  WriteFacts(w, ns, engine, spec_names, &fact_nodes);
  // 5. Derived facts.
  for (const DerivedFact& f : sorted_derived) {
    const Term s = Iri(ns.instance + RdfLocalName(f.subject));
    if (f.object.empty()) {
      w.WriteOnce(s, Rdf("type"), Iri(ns.cls + RdfLocalName(f.rel)));
    } else {
      w.WriteOnce(s, ns.rel + RdfLocalName(f.rel),
                  Iri(ns.instance + RdfLocalName(f.object)));
    }
  }
  w.Finish();
}

}  // namespace semap::rules
