// SPDX-License-Identifier: Apache-2.0
// WebServer: the live web view of semapd over HTTP (cpp-httplib, on
// threads of its own): one self-contained page, the floor plan as SVG, the
// present state as JSON, the batches as they are accepted as Server-Sent
// Events, and an optional navigation map overlay. It reads a MapFeed and
// never touches the World. Endpoints and formats: docs/web.md.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/common/error.h"
#include "maps/occupancy_grid.h"
#include "web/map_feed.h"

namespace semap::web {

/** Where to listen: an IPv4 address and a port (0: any free port). */
struct HttpAddress {
  std::string host = "127.0.0.1";
  int port = 0;
};

/**
 * Parses `PORT` or `HOST:PORT`; HOST is an IPv4 address (dotted quad) or
 * `localhost`, and defaults to 127.0.0.1 (loopback only).
 * @returns the address, or kBadValue naming the text and what is wrong.
 */
Expected<HttpAddress> ParseHttpAddress(const std::string& text);

/** Returns the navigation map to overlay, or nothing when there is none
 * (yet). Called on an HTTP thread. */
using NavmapProvider = std::function<std::optional<maps::OccupancyGrid>()>;

struct WebOptions {
  HttpAddress address;
  /** Unset: the page has no overlay toggle, /navmap.json answers 404. */
  NavmapProvider navmap;
  /** Concurrent /events streams; more are refused with 503 (each holds
   * one of the server's threads). */
  int max_event_streams = 4;
};

/** Not copyable or movable: its threads refer to it. */
class WebServer {
 public:
  /**
   * Binds the address (nothing is served before Start).
   * @throws Error kBadValue when it cannot be bound (in use, not an
   *   address of this host), naming the address.
   */
  WebServer(std::shared_ptr<MapFeed> feed, WebOptions options);
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;
  /** Stops (see Stop). */
  ~WebServer();

  /** The bound port (the one chosen when the address asked for 0). */
  int port() const;
  /** `http://HOST:PORT/`. */
  std::string url() const;

  /** Starts serving on a thread of its own. */
  void Start();
  /** Ends the event streams and stops serving; returns when the server's
   * threads have finished. Idempotent. */
  void Stop();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semap::web
