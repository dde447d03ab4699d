// SPDX-License-Identifier: Apache-2.0
// `semap check FILE`: loads a scene or a URDF, builds the world, compiles the
// relation specs and prints a summary (text or JSON). Also the input path the
// other commands share: telling a URDF from a scene, the import options of
// the command line, loading with progress on a terminal, reading update
// stream files, and turning every failure into one line on stderr with exit
// status 2.
#pragma once

#include <cstddef>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/query/relation_spec.h"
#include "core/scene/scene.h"
#include "core/world/world.h"
#include "incremental/update_batch.h"

namespace CLI {
class App;
}  // namespace CLI

namespace semap::apps {

/** Exit status: success. */
inline constexpr int kExitOk = 0;
/** Exit status: bad input (file, option value); one message on stderr. */
inline constexpr int kExitBadInput = 2;

/** What FILE holds. */
enum class InputKind { kScene, kUrdf };

/**
 * `.urdf` is a URDF and `.yaml`, `.yml`, `.json` are scenes (case-insensitive);
 * any other name is a URDF when its first 64 KiB contain `<robot`, a scene
 * otherwise (the scene reader then reports what is wrong). Reads at most
 * 64 KiB; a file that cannot be opened is left to the loader.
 */
InputKind DetectInputKind(const std::string& path);

/** Import settings given on the command line. */
struct InputOptions {
  /** `name=dir` entries of --package. */
  std::vector<std::string> packages;
  /** Drop meshes in formats the reader does not handle (e.g. .3ds). */
  bool skip_unsupported_meshes = false;
};

/** Registers --package and --skip-unsupported-meshes on a subcommand. */
void AddInputOptions(CLI::App& command, InputOptions* options);

/**
 * Loader settings for the options.
 * @throws Error kBadValue for a --package entry that is not `name=dir`.
 */
SceneOptions MakeSceneOptions(const InputOptions& options);

/**
 * Strict check of a URDF's XML declaration (`<?xml version=... ?>`), which
 * urdfdom does not look at: when present, its pseudo-attributes must be
 * `version` (required), then optionally `encoding` and `standalone`, each
 * quoted (so a misspelt `verison` is refused). Leading white space and the
 * version's value are not checked, as urdfdom does not check them (real
 * files have a blank first line, or version "0.0").
 * @throws Error kParse naming the file and the offending attribute.
 */
void CheckXmlDeclaration(const std::string& text, const std::string& path);

/**
 * Progress on stderr, shown only when stderr is a terminal: a phase name and
 * an optional count, rewritten in place at most ten times a second.
 */
class Progress {
 public:
  // Not copyable: owns the terminal line.
  explicit Progress(std::string command);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();

  bool enabled() const { return enabled_; }
  void Phase(const std::string& phase);
  void Count(size_t done, size_t total);
  /** Erases the progress line (before a message or the output). */
  void Clear();

 private:
  void Draw(const std::string& text, bool force);

  std::string command_;
  std::string phase_;
  bool enabled_ = false;
  bool drawn_ = false;
  double last_draw_ = -1.0;
};

/** A validated input: the world and its compiled relation specs. */
struct LoadedInput {
  InputKind kind = InputKind::kScene;
  std::string path;
  /**
   * The description. Its `instances` are released once the world is built
   * (the world holds them), so a million-instance scene is not kept twice.
   */
  SceneDescription scene;
  World world;
  /** Compiled specs, parallel to scene.relations. */
  std::vector<RelationSpec> specs;
  /** Import notes of every model (dropped meshes, parser warnings). */
  std::vector<std::string> warnings;
  double load_seconds = 0.0;   // reading and validating the file
  double build_seconds = 0.0;  // world and relation specs
};

/**
 * Loads FILE (scene or URDF), builds the world and compiles every relation
 * spec. A URDF becomes a one-model world with one instance at the origin,
 * named after the robot.
 * @throws Error for any bad input, with the file and element in its location.
 */
LoadedInput LoadInput(const std::string& path, const InputOptions& options,
                      Progress* progress);

/**
 * Flushes standard output. @throws Error kFileNotFound ("cannot write
 * the <what>") when it fails (a closed pipe, a full disk).
 */
void FlushStdout(const std::string& what);

/** The batches of an update stream file (JSON Lines), or every error in
 * it. @throws Error kFileNotFound when it cannot be read. */
Expected<std::vector<incremental::UpdateBatch>> ReadUpdateStream(
    const std::string& path);

/** The first error of a rejected update stream or batch read from `path`,
 * located in that file, with how many more followed. @pre !errors.empty() */
Error FirstBatchError(const std::vector<ErrorInfo>& errors,
                      const std::string& path);

/**
 * Writes `text` to the file `path`, or to standard output for "" or "-".
 * @throws Error kFileNotFound when the file cannot be opened or written.
 */
void WriteOutputFile(const std::string& text, const std::string& path);

/**
 * The one line RunReportingErrors prints after `semap COMMAND: error: ` for
 * `failure`: `FILE...: what [code]` (the file put in front when the message
 * does not name it; new lines and tabs folded into spaces). std::bad_alloc
 * reads "out of memory while reading FILE". The Python module raises its
 * errors with this text, so they read as the program's.
 */
std::string DescribeFailure(std::exception_ptr failure, const std::string& file);

/**
 * Runs `body` and returns its exit status; any exception it throws becomes
 * exactly one line on stderr (`semap COMMAND: error: FILE...: what [code]`)
 * and kExitBadInput. std::bad_alloc reads "out of memory while reading FILE".
 */
int RunReportingErrors(const std::string& command, const std::string& file,
                       Progress* progress, const std::function<int()>& body);

/** Registers `semap check`. */
void AddCheckCommand(CLI::App& app);

}  // namespace semap::apps
