// SPDX-License-Identifier: Apache-2.0
// The Python module `semap`: scenes loaded as the `semap` program loads them
// (apps/semap/check_command.h), one-shot queries parsed from the options of
// `semap query` (core/query/query_options.h), the maintained map
// (rules::SemanticMap) with update batches, its change stream, facts and
// `why`, and every failure raised as semap.Error with the program's message
// and exit status. Results are plain Python values: lists of struct-sequence
// tuples (Row, Neighbor, Change, Fact, Explanation) holding str, float and
// None. The GIL is released while the library loads, queries and applies;
// each Scene and Engine serialises its own calls.
#include <Python.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "apps/semap/check_command.h"
#include "core/common/error.h"
#include "core/query/query.h"
#include "core/query/query_options.h"
#include "core/query/relation_spec.h"
#include "incremental/update_batch.h"
#include "rules/semantic_map.h"

namespace py = pybind11;

namespace semap::python {
namespace {

// ---- Plain result types (struct sequences: tuples with field names) ------

PyStructSequence_Field kRowFields[] = {
    {"subject", "the subject's name (`mug_3`, or `kuka/link_7` per link)"},
    {"object", "the object's name"},
    {"value", "the measured quantity (distance, gap) or None"},
    {"label", "the relation of a calculus (rcc8, cardinal, ...) or None"},
    {nullptr, nullptr}};
PyStructSequence_Desc kRowDesc = {
    "semap.Row",
    "One answer of a pair query: (subject, object, value, label), as a row "
    "of `semap query`.",
    kRowFields, 4};

PyStructSequence_Field kNeighborFields[] = {
    {"name", "the party's name"},
    {"distance", "its minimum distance to the anchor (metres)"},
    {nullptr, nullptr}};
PyStructSequence_Desc kNeighborDesc = {
    "semap.Neighbor",
    "One answer of a nearest query (nearest_to=...): (name, distance).",
    kNeighborFields, 2};

PyStructSequence_Field kChangeFields[] = {
    {"seq", "the batch's seq (0: the initial grounding)"},
    {"op", "'+' (starts to hold), '-' (stops) or '~' (value changed)"},
    {"rel", "the relation spec or derived predicate"},
    {"subject", "the subject's name"},
    {"object", "the object's name, None for a unary derived fact"},
    {"value", "the measured quantity or None"},
    {"label", "the calculus relation or None"},
    {nullptr, nullptr}};
PyStructSequence_Desc kChangeDesc = {
    "semap.Change",
    "One line of the change stream: (seq, op, rel, "
    "subject, object, value, label). json() gives the line as `semap replay` "
    "prints it.",
    kChangeFields, 7};

PyStructSequence_Field kFactFields[] = {
    {"rel", "the relation spec or derived predicate"},
    {"subject", "the subject's name"},
    {"object", "the object's name, None for a unary derived fact"},
    {"value", "the value last reported on the change stream, or None"},
    {"label", "the calculus relation or None"},
    {nullptr, nullptr}};
PyStructSequence_Desc kFactDesc = {
    "semap.Fact", "A fact that holds now: (rel, subject, object, value, label).",
    kFactFields, 5};

PyStructSequence_Field kExplanationFields[] = {
    {"holds", "whether the fact holds"},
    {"text", "the explanation as `semap why` prints it"},
    {"tree", "the same as nested dicts (`semap why --json`)"},
    {nullptr, nullptr}};
PyStructSequence_Desc kExplanationDesc = {
    "semap.Explanation",
    "Why a fact holds, or why not: (holds, text, tree), down to the spatial "
    "facts with their tests, geometry kinds and values.",
    kExplanationFields, 3};

PyTypeObject* g_row = nullptr;
PyTypeObject* g_neighbor = nullptr;
PyTypeObject* g_change = nullptr;
PyTypeObject* g_fact = nullptr;
PyTypeObject* g_explanation = nullptr;
PyObject* g_error = nullptr;

PyObject* Str(const std::string& s) {
  PyObject* o = PyUnicode_FromStringAndSize(s.data(),
                                            static_cast<Py_ssize_t>(s.size()));
  if (!o) throw py::error_already_set();
  return o;
}
PyObject* None() {
  Py_INCREF(Py_None);
  return Py_None;
}
PyObject* StrOrNone(const std::string& s) { return s.empty() ? None() : Str(s); }
PyObject* Float(double v) { return PyFloat_FromDouble(v); }
PyObject* FloatOrNone(const std::optional<double>& v) {
  return v ? Float(*v) : None();
}

// A new struct sequence with its items (each reference stolen).
template <size_t N>
PyObject* Tuple(PyTypeObject* type, std::array<PyObject*, N> items) {
  PyObject* t = PyStructSequence_New(type);
  if (!t) throw py::error_already_set();
  for (size_t i = 0; i < N; ++i) {
    PyStructSequence_SetItem(t, static_cast<Py_ssize_t>(i), items[i]);
  }
  return t;
}

template <class T, class Make>
py::list ListOf(const std::vector<T>& items, Make make) {
  PyObject* list = PyList_New(static_cast<Py_ssize_t>(items.size()));
  if (!list) throw py::error_already_set();
  py::list owned = py::reinterpret_steal<py::list>(list);
  for (size_t i = 0; i < items.size(); ++i) {
    PyList_SET_ITEM(list, static_cast<Py_ssize_t>(i), make(items[i]));
  }
  return owned;
}

PyObject* MakeChange(const ChangeLine& c) {
  return Tuple<7>(g_change,
                  {PyLong_FromUnsignedLongLong(c.seq),
                   PyUnicode_FromOrdinal(static_cast<unsigned char>(c.op)),
                   Str(c.rel), Str(c.subject), StrOrNone(c.object),
                   FloatOrNone(c.value), StrOrNone(c.label)});
}

// A Change (or any 7-sequence of its fields) back as a change line.
ChangeLine ToChangeLine(py::handle change) {
  const py::sequence s = py::reinterpret_borrow<py::sequence>(change);
  if (s.size() != 7) throw py::type_error("a semap.Change has 7 fields");
  ChangeLine c;
  c.seq = s[0].cast<uint64_t>();
  const std::string op = s[1].cast<std::string>();
  if (op.size() != 1) throw py::value_error("op is one of '+', '-', '~'");
  c.op = op[0];
  c.rel = s[2].cast<std::string>();
  c.subject = s[3].cast<std::string>();
  if (!s[4].is_none()) c.object = s[4].cast<std::string>();
  if (!s[5].is_none()) c.value = s[5].cast<double>();
  if (!s[6].is_none()) c.label = s[6].cast<std::string>();
  return c;
}

// ---- Errors -----------------------------------------------------------------

// Raises semap.Error(message) with .code (the program's exit status),
// .kind (`unknown_frame`, ...; "" for failures without a code), .location
// and .errors (every message, the first being `message`).
[[noreturn]] void Raise(const std::string& message, const std::string& kind,
                        const std::string& location,
                        const std::vector<std::string>& errors) {
  py::object error = py::reinterpret_borrow<py::object>(g_error)(message);
  error.attr("code") = apps::kExitBadInput;
  error.attr("kind") = kind;
  error.attr("location") = location;
  error.attr("errors") = errors.empty() ? std::vector<std::string>{message}
                                        : errors;
  PyErr_SetObject(g_error, error.ptr());
  throw py::error_already_set();
}

// Runs `body`; a failure of the library becomes semap.Error with the text
// `semap <command>` prints for it after `error: ` (apps::DescribeFailure).
template <class F>
auto Reporting(const std::string& file, F&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const py::error_already_set&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;  // TypeError, ValueError, ... raised by the binding itself
  } catch (const Error& e) {
    Raise(apps::DescribeFailure(std::current_exception(), file),
          ToString(e.code()), e.info().location, {});
  } catch (...) {
    Raise(apps::DescribeFailure(std::current_exception(), file), "", "", {});
  }
}

// A rejected batch or update text: the first error as the program prints it
// (ErrorInfo::ToString, after `prefix`), every error in .errors.
[[noreturn]] void RaiseErrors(const std::vector<ErrorInfo>& errors,
                              const std::string& prefix) {
  std::vector<std::string> all;
  for (const ErrorInfo& e : errors) all.push_back(prefix + e.ToString());
  Raise(all.front(), ToString(errors.front().code), errors.front().location,
        all);
}

// ---- Options ----------------------------------------------------------------

// An option value as `semap query` receives it on its command line: None
// (not given), a str as is, a number as Python writes it (repr: shortest
// round trip).
std::string OptionText(const py::handle& v) {
  if (v.is_none()) return {};
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::bool_>(v)) {
    throw py::type_error("a query option takes a str or a number, not bool");
  }
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) {
    return py::repr(v).cast<std::string>();
  }
  throw py::type_error("a query option takes a str or a number, not " +
                       py::type::of(v).attr("__name__").cast<std::string>());
}

// The keyword arguments of query(), by their names in QueryOptions
// (`semap query --subject-geometry` is subject_geometry=).
QueryOptions ToQueryOptions(const py::kwargs& kw) {
  QueryOptions o;
  std::pair<const char*, std::string*> text[] = {
      {"test", &o.test},
      {"subject", &o.subject},
      {"object", &o.object},
      {"subject_geometry", &o.subject_geometry},
      {"object_geometry", &o.object_geometry},
      {"geometry", &o.geometry},
      {"range", &o.range},
      {"gap", &o.gap},
      {"mode", &o.mode},
      {"model", &o.model},
      {"scale", &o.scale},
      {"frame", &o.frame},
      {"sort", &o.sort},
      {"min", &o.min},
      {"max", &o.max},
      {"limit", &o.limit},
      {"nearest_to", &o.nearest_to},
      {"k", &o.k}};
  for (auto [key, value] : kw) {
    const std::string name = key.cast<std::string>();
    if (name == "per_link") {
      o.per_link = value.cast<bool>();
      continue;
    }
    bool known = false;
    for (auto& [option, field] : text) {
      if (name == option) {
        *field = OptionText(value);
        known = true;
        break;
      }
    }
    if (!known) {
      throw py::type_error("query() got an unexpected keyword argument '" +
                           name + "'");
    }
  }
  return o;
}

// What a query answers, named, before it becomes Python objects.
struct RowText {
  std::string subject;
  std::string object;
  std::optional<double> value;
  std::string label;
};
struct NeighborText {
  std::string name;
  double distance = 0.0;
};
using Answer = std::variant<std::vector<RowText>, std::vector<NeighborText>>;

Answer RunParsed(const World& world, const ParsedQuery& q) {
  if (const auto* pairs = std::get_if<Query>(&q)) {
    const std::vector<PairFact> facts = RunQuery(world, *pairs);
    std::vector<RowText> rows;
    rows.reserve(facts.size());
    for (const PairFact& f : facts) {
      rows.push_back({PartyName(world, f.subject), PartyName(world, f.object),
                      f.value, f.label});
    }
    return rows;
  }
  const std::vector<Neighbor> found =
      RunNearest(world, std::get<NearestQuery>(q));
  std::vector<NeighborText> out;
  out.reserve(found.size());
  for (const Neighbor& n : found) {
    out.push_back({PartyName(world, n.party), n.distance});
  }
  return out;
}

py::list ToPython(const Answer& answer) {
  if (const auto* rows = std::get_if<std::vector<RowText>>(&answer)) {
    return ListOf(*rows, [](const RowText& r) {
      return Tuple<4>(g_row, {Str(r.subject), Str(r.object),
                              FloatOrNone(r.value), StrOrNone(r.label)});
    });
  }
  return ListOf(std::get<std::vector<NeighborText>>(answer),
                [](const NeighborText& n) {
                  return Tuple<2>(g_neighbor, {Str(n.name), Float(n.distance)});
                });
}

apps::InputOptions ToInputOptions(const std::vector<std::string>& packages,
                                  bool skip_unsupported_meshes) {
  apps::InputOptions o;
  o.packages = packages;
  o.skip_unsupported_meshes = skip_unsupported_meshes;
  return o;
}

// ---- Update batches ---------------------------------------------------------

incremental::PoseValue ToPose(const std::array<double, 3>& xyz,
                              const std::optional<std::array<double, 4>>& quat,
                              const std::optional<std::array<double, 3>>& rpy) {
  incremental::PoseValue p;
  p.xyz = xyz;
  p.quat = quat;
  p.rpy = rpy;
  return p;
}

// The batches of a parsed update stream; errors as `semap replay` prints
// them (after `prefix`: the file's name and `: ` for a file).
std::vector<incremental::UpdateBatch> Batches(
    Expected<std::vector<incremental::UpdateBatch>> parsed,
    const std::string& prefix) {
  if (!parsed) RaiseErrors(parsed.errors(), prefix);
  return std::move(parsed.value());
}

std::vector<incremental::UpdateBatch> ParseUpdates(const std::string& text) {
  std::optional<Expected<std::vector<incremental::UpdateBatch>>> parsed;
  {
    py::gil_scoped_release nogil;
    parsed.emplace(incremental::ParseUpdateStream(text));
  }
  return Batches(std::move(*parsed), "");
}

// A dict (one update line), a list of dicts (one batch: the last line
// closes it) or a str of JSON Lines, as one batch.
incremental::UpdateBatch ToBatch(const py::handle& updates) {
  std::string text;
  if (py::isinstance<py::str>(updates)) {
    text = updates.cast<std::string>();
  } else if (py::isinstance<py::dict>(updates) ||
             py::isinstance<py::list>(updates) ||
             py::isinstance<py::tuple>(updates)) {
    const py::object dumps = py::module_::import("json").attr("dumps");
    if (py::isinstance<py::dict>(updates)) {
      text = dumps(updates).cast<std::string>();
    } else {
      const py::sequence lines = py::reinterpret_borrow<py::sequence>(updates);
      for (size_t i = 0; i < lines.size(); ++i) {
        py::object line = lines[i];
        if (!py::isinstance<py::dict>(line)) {
          throw py::type_error("a batch given as a list holds dicts, one "
                               "update each");
        }
        if (i + 1 == lines.size()) {
          py::dict closed(line);
          closed["commit"] = true;
          line = closed;
        }
        text += dumps(line).cast<std::string>() + "\n";
      }
      if (lines.size() == 0) text = "{\"commit\": true}";
    }
  } else {
    throw py::type_error(
        "apply() takes a semap.Batch, a dict (one update), a list of dicts "
        "(one batch) or a str of JSON Lines");
  }
  std::vector<incremental::UpdateBatch> batches = ParseUpdates(text);
  if (batches.size() > 1) {
    Raise("the updates hold " + std::to_string(batches.size()) +
              " batches; apply() takes one (close a batch with "
              "\"commit\": true, or apply each of semap.parse_updates())",
          ToString(ErrorCode::kBadValue), "", {});
  }
  return batches.empty() ? incremental::UpdateBatch{} : std::move(batches[0]);
}

// ---- Scene ------------------------------------------------------------------

// `answer()` (a query) with the GIL released and `mutex` held, as Row or
// Neighbor tuples; failures as the program reports them for FILE `path`.
template <class F>
py::list Answered(const std::string& path, std::mutex& mutex, F answer) {
  return Reporting(path, [&] {
    Answer a;
    {
      py::gil_scoped_release nogil;
      std::lock_guard lock(mutex);
      a = answer();
    }
    return ToPython(a);
  });
}


// LoadInput (as the program loads FILE) with the GIL released, then
// `then(input, progress)` before the GIL is taken back; its result.
template <class F>
auto LoadThen(const std::string& path, const apps::InputOptions& options,
              F then) {
  return Reporting(path, [&] {
    py::gil_scoped_release nogil;
    apps::Progress progress("load");
    apps::LoadedInput input = apps::LoadInput(path, options, &progress);
    auto result = then(input, progress);
    progress.Clear();
    return result;
  });
}


/** A loaded scene (or URDF) for one-shot queries. Not copyable. */
class Scene {
 public:
  Scene(const std::string& path, const apps::InputOptions& options)
      : input_(Load(path, options)), rules_(CompileRules(input_)) {}
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  py::list Ask(const py::kwargs& kw) {
    const QueryOptions options = ToQueryOptions(kw);
    return Answered(input_.path, mutex_, [&] { return AskLocked(options); });
  }

  // The C++ side of Ask alone, `repeats` times, for bench/: seconds and
  // the rows of one answer (warm the geometry cache with Ask first).
  std::pair<double, size_t> TimeAsk(int repeats, const py::kwargs& kw) {
    const QueryOptions options = ToQueryOptions(kw);
    return Reporting(input_.path, [&] {
      py::gil_scoped_release nogil;
      std::lock_guard lock(mutex_);
      size_t rows = 0;
      const auto start = std::chrono::steady_clock::now();
      for (int i = 0; i < repeats; ++i) {
        const Answer a = AskLocked(options);
        rows = std::visit([](const auto& v) { return v.size(); }, a);
      }
      return std::pair{std::chrono::duration<double>(
                           std::chrono::steady_clock::now() - start)
                           .count(),
                       rows};
    });
  }

  const std::string& path() const { return input_.path; }
  const World& world() const { return map_ ? map_->engine().world() : input_.world; }
  std::vector<std::string> instances() const {
    std::vector<std::string> names;
    for (InstanceId id : world().instances()) {
      names.push_back(world().instance(id).name());
    }
    return names;
  }
  std::vector<std::string> relations() const {
    std::vector<std::string> names;
    for (const RelationSpecDesc& r : input_.scene.relations) {
      names.push_back(r.name);
    }
    return names;
  }
  std::vector<std::string> warnings() const { return input_.warnings; }

 private:
  static apps::LoadedInput Load(const std::string& path,
                                const apps::InputOptions& options) {
    return LoadThen(path, options,
                    [](apps::LoadedInput& input, apps::Progress&) {
                      return std::move(input);
                    });
  }

  // The scene's rules, compiled once (`semap query` compiles them per
  // query to see whether a side selects a derived class).
  static std::optional<rules::Program> CompileRules(
      const apps::LoadedInput& input) {
    return Reporting(input.path, [&] {
      py::gil_scoped_release nogil;
      return rules::CompileSceneRules(input.scene);
    });
  }

  // As `semap query`: a side over a class the rules give members to runs
  // on the rules' map (built on first need, then kept).
  Answer AskLocked(const QueryOptions& options) {
    const ParsedQuery q =
        ParseQueryOptions(world(), options, OptionNames::kCommandLine);
    if (!map_ && rules::SelectsDerivedClass(rules_, q)) {
      map_.emplace(std::move(input_.world), input_.scene);
    }
    return RunParsed(world(), q);
  }

  apps::LoadedInput input_;
  std::optional<rules::Program> rules_;
  std::optional<rules::SemanticMap> map_;
  std::mutex mutex_;
};

// ---- Engine -----------------------------------------------------------------

/** The maintained map of a scene. Not copyable. */
class Engine {
 public:
  Engine(const std::string& path, const apps::InputOptions& options)
      : path_(path), map_(Build(path, options)) {}
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  py::list Initial() {
    incremental::ChangeSet set;
    {
      py::gil_scoped_release nogil;
      std::lock_guard lock(mutex_);
      set = map_.InitialGrounding();
    }
    return ListOf(set.changes, MakeChange);
  }

  py::list Facts(const std::optional<std::string>& relation) {
    incremental::ChangeSet set;
    {
      py::gil_scoped_release nogil;
      std::lock_guard lock(mutex_);
      set = map_.InitialGrounding();
    }
    std::vector<ChangeLine> kept;
    bool known = !relation;
    for (ChangeLine& c : set.changes) {
      if (relation && c.rel != *relation) continue;
      known = true;
      kept.push_back(std::move(c));
    }
    if (!known && !IsRelation(*relation)) {
      Raise("Engine.facts: no relation or derived predicate named \"" +
                *relation + "\"",
            ToString(ErrorCode::kUnknownRelation), "Engine.facts", {});
    }
    return ListOf(kept, [](const ChangeLine& c) {
      return Tuple<5>(g_fact, {Str(c.rel), Str(c.subject), StrOrNone(c.object),
                               FloatOrNone(c.value), StrOrNone(c.label)});
    });
  }

  py::list Apply(const incremental::UpdateBatch& batch) {
    Expected<incremental::ChangeSet> result = ApplyReleased(batch);
    if (!result) RaiseErrors(result.errors(), "");
    return ListOf(result->changes, MakeChange);
  }

  py::list ApplyAny(const py::object& updates) { return Apply(ToBatch(updates)); }

  // The C++ side of Apply alone, for bench/: applies the batches in turn,
  // `repeats` rounds; seconds spent in SemanticMap::Apply.
  double TimeApply(const std::vector<incremental::UpdateBatch>& batches,
                   int repeats) {
    py::gil_scoped_release nogil;
    std::lock_guard lock(mutex_);
    const auto start = std::chrono::steady_clock::now();
    for (int r = 0; r < repeats; ++r) {
      for (const incremental::UpdateBatch& b : batches) {
        if (!map_.Apply(b)) throw Error(ErrorCode::kBadValue, "", "rejected");
      }
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         start)
        .count();
  }

  py::object Why(const std::string& fact) {
    rules::Explanation e = Reporting(path_, [&] {
      py::gil_scoped_release nogil;
      std::lock_guard lock(mutex_);
      return map_.Why(rules::ParseFactName(fact));
    });
    const py::object tree = py::module_::import("json").attr("loads")(e.ToJson());
    return py::reinterpret_steal<py::object>(Tuple<3>(
        g_explanation,
        {PyBool_FromLong(e.holds), Str(e.ToText()), tree.inc_ref().ptr()}));
  }

  py::list Ask(const py::kwargs& kw) {
    const QueryOptions options = ToQueryOptions(kw);
    return Answered(path_, mutex_, [&] {
      const World& world = map_.engine().world();
      return RunParsed(
          world, ParseQueryOptions(world, options, OptionNames::kCommandLine));
    });
  }

  uint64_t seq() const { return map_.engine().seq(); }
  const std::string& path() const { return path_; }
  std::vector<std::string> relations() const {
    return map_.engine().spec_names();
  }

 private:
  static rules::SemanticMap Build(const std::string& path,
                                  const apps::InputOptions& options) {
    return LoadThen(path, options,
                    [](apps::LoadedInput& input, apps::Progress& progress) {
                      progress.Phase("grounding");
                      return rules::SemanticMap(std::move(input.world),
                                                input.scene);
                    });
  }

  Expected<incremental::ChangeSet> ApplyReleased(
      const incremental::UpdateBatch& batch) {
    py::gil_scoped_release nogil;
    std::lock_guard lock(mutex_);
    return map_.Apply(batch);
  }

  bool IsRelation(const std::string& name) const {
    if (map_.engine().FindSpec(name)) return true;
    if (!map_.has_rules()) return false;
    try {
      (void)map_.Why(rules::FactName{name, "", ""});
      return true;
    } catch (const Error&) {
      return false;
    }
  }

  std::string path_;
  rules::SemanticMap map_;
  std::mutex mutex_;
};

PyObject* ChangeJson(PyObject* self, PyObject*) {
  try {
    return Str(FormatChangeLine(ToChangeLine(self)));
  } catch (py::error_already_set& e) {
    e.restore();
    return nullptr;
  } catch (const std::exception& e) {
    PyErr_SetString(PyExc_TypeError, e.what());
    return nullptr;
  }
}
PyMethodDef kChangeJson = {
    "json", ChangeJson, METH_NOARGS,
    "json() -> str\n\nThe change as one line of `semap replay`'s output "
    "(JSON, no newline)."};

PyTypeObject* NewType(PyStructSequence_Desc* desc) {
  PyTypeObject* type = PyStructSequence_NewType(desc);
  if (!type) throw py::error_already_set();
  return type;
}

constexpr const char* kModuleDoc = R"doc(semap: the qualitative spatial relations of a robot's semantic map, kept true
while the world moves.

The same library as the `semap` program, from Python:

    import semap
    scene = semap.load("examples/office/office.yaml")
    scene.query(test="inside", subject="Object", object="room_1",
                geometry="footprint2d")           # [Row(subject, object, value, label), ...]
    scene.query(subject="Mug", nearest_to="office_chair_1", k=3,
                geometry="hull3d")                # [Neighbor(name, distance), ...]

    engine = semap.Engine("examples/office/office.yaml")
    engine.initial()                              # seq 0: every fact, as Change tuples
    for batch in semap.read_updates("examples/office/carry_mug.jsonl"):
        for change in engine.apply(batch):        # the change stream of `semap replay`
            print(change.json())
    engine.why("Office(room_5)").text             # as `semap why`

Query options are those of `semap query`, as keywords (`--subject-geometry`
is subject_geometry=); numbers may be given as int or float. Error messages
name the options as the program does (`--subject-geometry`), so that they
read the same. Results are lists of tuples with field names (Row, Neighbor,
Change, Fact, Explanation) holding str, float and None.

Bad input raises semap.Error: str(error) is the line the program prints after
`error: ` (for rejected updates, after `rejected: `), error.code its exit
status (2), error.kind the error code the program prints in brackets
(`unknown_class`, ...), error.errors every message. The GIL is released
while the library loads, queries and applies.)doc";

}  // namespace
}  // namespace semap::python

PYBIND11_MODULE(semap, m) {
  using namespace semap;
  using namespace semap::python;
  namespace inc = semap::incremental;
  m.doc() = kModuleDoc;
  m.attr("__version__") = SEMAP_VERSION;
  m.attr("EXIT_BAD_INPUT") = apps::kExitBadInput;

  g_error = PyErr_NewExceptionWithDoc(
      "semap.Error",
      "Bad input: a scene, an option, an update or a fact the library "
      "refused.\n\nstr(error) is the message `semap` prints; attributes: "
      "code (the program's exit status, 2), kind (`unknown_frame`, ...; '' "
      "when the failure has no code), location (where, as the library names "
      "it), errors (every message of a rejected batch; the first is "
      "str(error)).",
      PyExc_Exception, nullptr);
  if (!g_error) throw py::error_already_set();
  m.attr("Error") = py::reinterpret_borrow<py::object>(g_error);

  g_row = NewType(&kRowDesc);
  g_neighbor = NewType(&kNeighborDesc);
  g_change = NewType(&kChangeDesc);
  g_fact = NewType(&kFactDesc);
  g_explanation = NewType(&kExplanationDesc);
  {
    PyObject* method =
        PyDescr_NewMethod(g_change, &kChangeJson);
    if (!method || PyObject_SetAttrString(reinterpret_cast<PyObject*>(g_change),
                                          "json", method) != 0) {
      throw py::error_already_set();
    }
    Py_DECREF(method);
  }
  m.attr("Row") = py::reinterpret_borrow<py::object>(
      reinterpret_cast<PyObject*>(g_row));
  m.attr("Neighbor") = py::reinterpret_borrow<py::object>(
      reinterpret_cast<PyObject*>(g_neighbor));
  m.attr("Change") = py::reinterpret_borrow<py::object>(
      reinterpret_cast<PyObject*>(g_change));
  m.attr("Fact") = py::reinterpret_borrow<py::object>(
      reinterpret_cast<PyObject*>(g_fact));
  m.attr("Explanation") = py::reinterpret_borrow<py::object>(
      reinterpret_cast<PyObject*>(g_explanation));

  py::class_<inc::UpdateBatch>(m, "Batch", R"doc(An update batch, applied all-or-nothing by Engine.apply().

Each method appends one update (a line of the update stream) and returns the
batch, so calls chain:

    semap.Batch().pose("mug_2", [1.0, 2.0, 0.75], quat=[0, 0, 0, 1]).remove("mug_9")

Values are checked when the batch is applied (finite numbers, normalisable
quaternions, known names).)doc")
      .def(py::init<>(), "An empty batch (applying it still advances seq).")
      .def(
          "pose",
          [](inc::UpdateBatch& b, const std::string& frame,
             const std::array<double, 3>& xyz,
             const std::optional<std::array<double, 4>>& quat,
             const std::optional<std::array<double, 3>>& rpy)
              -> inc::UpdateBatch& {
            return b.Pose(frame, ToPose(xyz, quat, rpy));
          },
          py::arg("frame"), py::arg("xyz"), py::arg("quat") = py::none(),
          py::arg("rpy") = py::none(), py::return_value_policy::reference_internal,
          "Sets the pose of `frame` in its parent: xyz and a quaternion "
          "[x, y, z, w] or rpy (neither: no rotation).")
      .def(
          "joints",
          [](inc::UpdateBatch& b, const std::string& instance,
             const JointValues& positions) -> inc::UpdateBatch& {
            return b.Joints(instance, positions);
          },
          py::arg("instance"), py::arg("positions"),
          py::return_value_policy::reference_internal,
          "Sets joint positions of an instance: {joint name: value}.")
      .def(
          "add",
          [](inc::UpdateBatch& b, const std::string& name,
             const std::string& model, const std::string& parent,
             const std::array<double, 3>& xyz,
             const std::optional<std::array<double, 4>>& quat,
             const std::optional<std::array<double, 3>>& rpy,
             const JointValues& joints) -> inc::UpdateBatch& {
            inc::AddUpdate add;
            add.name = name;
            add.model = model;
            add.parent = parent;
            add.pose = ToPose(xyz, quat, rpy);
            add.joints = joints;
            b.updates.push_back(inc::Update{std::move(add), 0, std::nullopt});
            return b;
          },
          py::arg("name"), py::arg("model"), py::arg("parent") = "map",
          py::arg("xyz") = std::array<double, 3>{0, 0, 0},
          py::arg("quat") = py::none(), py::arg("rpy") = py::none(),
          py::arg("joints") = JointValues{},
          py::return_value_policy::reference_internal,
          "Adds an instance of `model` under `parent` at the pose given.")
      .def(
          "remove",
          [](inc::UpdateBatch& b, const std::string& name)
              -> inc::UpdateBatch& { return b.Remove(name); },
          py::arg("name"), py::return_value_policy::reference_internal,
          "Removes an instance (frames attached to it stay put).")
      .def(
          "reparent",
          [](inc::UpdateBatch& b, const std::string& frame,
             const std::string& parent, const std::string& keep)
              -> inc::UpdateBatch& {
            if (keep != "world" && keep != "relative") {
              throw py::value_error("keep is \"world\" or \"relative\", not \"" +
                                    keep + "\"");
            }
            return b.Reparent(frame, parent,
                              keep == "world" ? KeepPose::kWorld
                                              : KeepPose::kRelative);
          },
          py::arg("frame"), py::arg("parent"), py::arg("keep") = "world",
          py::return_value_policy::reference_internal,
          "Moves `frame` under `parent`, keeping its world pose "
          "(keep=\"world\") or its pose in the parent (\"relative\").")
      .def(
          "remove_relation",
          [](inc::UpdateBatch& b, const std::string& name)
              -> inc::UpdateBatch& { return b.RemoveRelation(name); },
          py::arg("name"), py::return_value_policy::reference_internal,
          "Removes a maintained relation spec.")
      .def("__len__", &inc::UpdateBatch::size)
      .def(
          "lines",
          [](const inc::UpdateBatch& b) { return inc::WriteUpdateLines(b); },
          "The batch as update-stream lines (JSON Lines, `\"commit\": true` "
          "on the last), as a store records it.")
      .def("__repr__", [](const inc::UpdateBatch& b) {
        return "<semap.Batch of " + std::to_string(b.size()) + " updates>";
      });

  m.def(
      "parse_updates",
      [](const std::string& text) { return ParseUpdates(text); },
      py::arg("text"),
      "parse_updates(text) -> list[Batch]\n\nThe batches of an update stream "
      "(JSON Lines; a line with \"commit\": true closes a batch, otherwise "
      "every line is one). Raises semap.Error naming the line.");
  m.def(
      "read_updates",
      [](const std::string& path) {
        std::optional<Expected<std::vector<incremental::UpdateBatch>>> parsed;
        try {
          py::gil_scoped_release nogil;
          parsed.emplace(apps::ReadUpdateStream(path));
        } catch (const Error& e) {
          // `semap replay: <what>`, as the program reports an unreadable
          // stream.
          Raise(e.what(), ToString(e.code()), e.info().location, {});
        }
        return Batches(std::move(*parsed), path + ": ");
      },
      py::arg("path"),
      "read_updates(path) -> list[Batch]\n\nThe batches of an update stream "
      "file, as `semap replay` reads it; errors as it prints them.");
  m.def(
      "format_change",
      [](py::handle change) { return FormatChangeLine(ToChangeLine(change)); },
      py::arg("change"),
      "format_change(change) -> str\n\nThe change-stream line of a Change "
      "(the same as change.json()).");

  py::class_<Scene>(m, "Scene", R"doc(A scene (or URDF) loaded for one-shot queries; semap.load() makes one.

query() answers as `semap query` on the file does. The scene does not change:
for a world that moves, use Engine.)doc")
      .def("query", &Scene::Ask,
           R"doc(query(**options) -> list[Row] | list[Neighbor]

A one-shot query with the options of `semap query`, as keywords:
test, subject, object (a class, an instance, `a,b,...` or `*`), geometry,
subject_geometry, object_geometry, range, gap, mode, model, scale, frame,
per_link (bool), sort, min, max, limit; or nearest_to (a frame, an instance
or `x,y,z`) with k or range. A pair query gives Row(subject, object, value,
label) tuples, a nearest query Neighbor(name, distance) tuples, in the
program's order. A side over a class the rules derive (`Office`) is answered
on the rules' map. Raises semap.Error with the program's message.)doc")
      .def("_time_query", &Scene::TimeAsk, py::arg("repeats"),
           "For bench/: the seconds `repeats` runs of the query take in C++ "
           "(answers named, not made Python objects), and the rows of one.")
      .def_property_readonly("path", &Scene::path, "The file loaded.")
      .def_property_readonly("instances", &Scene::instances,
                             "The instances' names, in the world's order.")
      .def_property_readonly("relations", &Scene::relations,
                             "The relation specs of the scene, by name.")
      .def_property_readonly("warnings", &Scene::warnings,
                             "Import notes (dropped meshes, parser warnings).")
      .def("__repr__", [](const Scene& s) {
        return "<semap.Scene " + s.path() + ": " +
               std::to_string(s.world().num_instances()) + " instances>";
      });

  m.def(
      "load",
      [](const std::string& path, const std::vector<std::string>& packages,
         bool skip_unsupported_meshes) {
        return std::make_unique<Scene>(
            path, ToInputOptions(packages, skip_unsupported_meshes));
      },
      py::arg("path"), py::arg("packages") = std::vector<std::string>{},
      py::arg("skip_unsupported_meshes") = false,
      R"doc(load(path, packages=[], skip_unsupported_meshes=False) -> Scene

Loads a scene (.yaml, .yml, .json) or a URDF as `semap check` does: the world
built and every relation spec compiled. packages are `name=dir` entries (as
--package). Raises semap.Error with the program's message.)doc");

  py::class_<Engine>(m, "Engine", R"doc(Engine(path, packages=[], skip_unsupported_meshes=False)

The maintained map of a scene: the spatial facts of its relation specs and
the facts its rules derive, kept current batch by batch (rules::SemanticMap,
as `semap replay` and semapd run it).

    engine = semap.Engine("examples/office/office.yaml")
    changes = engine.apply(semap.Batch().pose("mug_2", [10.0, 4.0, 0.75]))

apply() is all-or-nothing: a refused batch raises semap.Error and leaves the
world and the facts as they were.)doc")
      .def(py::init([](const std::string& path,
                       const std::vector<std::string>& packages,
                       bool skip_unsupported_meshes) {
             return std::make_unique<Engine>(
                 path, ToInputOptions(packages, skip_unsupported_meshes));
           }),
           py::arg("path"), py::arg("packages") = std::vector<std::string>{},
           py::arg("skip_unsupported_meshes") = false,
           "Loads and grounds the scene, then evaluates its rules.")
      .def("initial", &Engine::Initial,
           "initial() -> list[Change]\n\nEvery fact that holds now as seq-0 "
           "`+` changes: the first part of `semap replay`'s output.")
      .def("apply", &Engine::Apply, py::arg("batch"),
           R"doc(apply(batch) -> list[Change]

Applies one batch: a semap.Batch, a dict (one update line, as in the update
stream), a list of dicts (one batch) or a str of JSON Lines holding one
batch. Returns the batch's changes (spatial and derived, one seq, sorted
by op, rel, subject, object). Raises semap.Error for a refused batch, with
the message `semap replay` prints after `rejected: `; nothing changes then.)doc")
      .def("apply", &Engine::ApplyAny, py::arg("batch"))
      .def("_time_apply", &Engine::TimeApply, py::arg("batches"),
           py::arg("repeats"),
           "For bench/: applies the batches in turn, `repeats` rounds, in C++; "
           "the seconds spent.")
      .def("facts", &Engine::Facts, py::arg("relation") = py::none(),
           "facts(relation=None) -> list[Fact]\n\nThe facts that hold now "
           "(of one relation or derived predicate, or all), sorted.")
      .def("why", &Engine::Why, py::arg("fact"),
           R"doc(why(fact) -> Explanation

Why a fact such as "Office(room_5)" or "in_room(mug_2, room_4)" holds, or why
it does not, as `semap why` prints it (text) and as its --json (tree).)doc")
      .def("query", &Engine::Ask,
           "query(**options) -> list[Row] | list[Neighbor]\n\nScene.query() "
           "on the world as it is now (after the batches applied).")
      .def_property_readonly("seq", &Engine::seq,
                             "The seq of the last batch applied (0 before any).")
      .def_property_readonly("path", &Engine::path, "The scene file.")
      .def_property_readonly("relations", &Engine::relations,
                             "The maintained relation specs, by name.")
      .def("__repr__", [](const Engine& e) {
        return "<semap.Engine " + e.path() + " at seq " +
               std::to_string(e.seq()) + ">";
      });
}
