// SPDX-License-Identifier: Apache-2.0
// The `semap` command line: subcommands check, ground, query, replay, why,
// export, navmap, render and inventory. Exit status 0 on success, 2 for bad input or a usage error (one message on stderr).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include "apps/semap/check_command.h"
#include "apps/semap/export_command.h"
#include "apps/semap/ground_command.h"
#include "apps/semap/inventory_command.h"
#include "apps/semap/navmap_command.h"
#include "apps/semap/query_command.h"
#include "apps/semap/render_command.h"
#include "apps/semap/replay_command.h"
#include "apps/semap/store_command.h"
#include "apps/semap/why_command.h"

namespace {

// "semap" or "semap query": the subcommand being parsed, if any.
std::string CommandName(const CLI::App& app) {
  std::string name = "semap";
  for (const CLI::App* sub : app.get_subcommands()) name += " " + sub->get_name();
  return name;
}

// The message on one line (CLI11's may hold a newline).
std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n') c = ' ';
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app{
        "semap: qualitative spatial relations of a robot's semantic map",
        "semap"};
    app.require_subcommand(1);
    semap::apps::AddCheckCommand(app);
    semap::apps::AddGroundCommand(app);
    semap::apps::AddQueryCommand(app);
    semap::apps::AddReplayCommand(app);
    semap::apps::AddWhyCommand(app);
    semap::apps::AddExportCommand(app);
    semap::apps::AddNavmapCommand(app);
    semap::apps::AddInventoryCommand(app);
    semap::apps::AddRenderCommand(app);
    semap::apps::AddStoreCommands(app);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      // RuntimeError carries a command's own exit status (already
      // reported); help and version exit 0. Any other parse error is bad
      // input, reported like every other: one line, exit 2.
      if (e.get_name() == "RuntimeError" || e.get_exit_code() == 0) {
        return app.exit(e);
      }
      std::fprintf(stderr, "%s: error: %s (--help lists the options)\n",
                   CommandName(app).c_str(), OneLine(e.what()).c_str());
      return semap::apps::kExitBadInput;
    }
  } catch (const std::bad_alloc&) {
    std::fputs("semap: error: out of memory\n", stderr);
    return semap::apps::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "semap: error: %s\n", e.what());
    return semap::apps::kExitBadInput;
  }
  return semap::apps::kExitOk;
}
