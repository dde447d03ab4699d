// SPDX-License-Identifier: Apache-2.0
// The store's options as command-line flags, shared by `semap replay` and
// semapd: --sync, --snapshot-batches, --snapshot-seconds, --keep-seconds,
// --keep-intervals, --store-max-bytes.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "store/store.h"

namespace semap::apps {

struct StoreFlags {
  store::StoreOptions options;
  std::string sync = "full";

  void Add(CLI::App& cmd) {
    cmd.add_option("--sync", sync,
                   "full: every batch survives power loss (default); "
                   "normal: survives a crash of the process, may lose the "
                   "last batches on power loss")
        ->check(CLI::IsMember({"full", "normal"}));
    cmd.add_option("--snapshot-batches", options.snapshot_batches,
                   "Snapshot after this many batches (0: never by count)")
        ->capture_default_str();
    cmd.add_option("--snapshot-seconds", options.snapshot_seconds,
                   "Snapshot after this many seconds (0: never by time)")
        ->capture_default_str();
    cmd.add_option("--keep-seconds", options.keep_seconds,
                   "History: prune intervals that ended this long before "
                   "the latest batch (0: keep)");
    cmd.add_option("--keep-intervals", options.keep_intervals,
                   "History: keep at most this many ended intervals (0: all)");
    cmd.add_option("--store-max-bytes", options.max_bytes,
                   "Cap on the store file; a batch that does not fit is "
                   "refused (0: none)");
  }

  store::StoreOptions Get() const {
    store::StoreOptions o = options;
    o.sync = sync == "normal" ? store::Sync::kNormal : store::Sync::kFull;
    return o;
  }
};

}  // namespace semap::apps
