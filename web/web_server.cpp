// SPDX-License-Identifier: Apache-2.0
// WebServer over cpp-httplib: the routes, the event streams and the
// address parsing.
#include "web/web_server.h"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <utility>

#include "web/floor_plan.h"
#include "web/sse.h"

// After Eigen (through the headers above): httplib.h brings <resolv.h>,
// whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace semap::web {

// The page (web/page.html), embedded at build time.
extern const char kPageHtml[];

namespace {

// How long an event stream waits for a batch before it looks at the server
// again, and how often an idle stream sends a comment (which is how a
// closed connection is noticed).
constexpr std::chrono::milliseconds kEventWait{250};
constexpr std::chrono::seconds kKeepAlive{2};

void NoStore(httplib::Response& res) {
  res.set_header("Cache-Control", "no-store");
}

void SendError(httplib::Response& res, int status, const std::string& what) {
  res.status = status;
  NoStore(res);
  res.set_content(
      "{\"error\":\"" + what + "\"}\n", "application/json");
}

std::optional<uint64_t> ParseSeq(const std::string& text) {
  uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return value;
}

}  // namespace

Expected<HttpAddress> ParseHttpAddress(const std::string& text) {
  HttpAddress address;
  std::string port = text;
  const size_t colon = text.rfind(':');
  if (colon != std::string::npos) {
    address.host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  const auto bad = [&](const std::string& why) {
    return Expected<HttpAddress>(ErrorInfo{
        ErrorCode::kBadValue, "--http",
        "\"" + text + "\" is not HOST:PORT or PORT: " + why});
  };
  if (address.host == "localhost") address.host = "127.0.0.1";
  in_addr parsed{};
  if (inet_pton(AF_INET, address.host.c_str(), &parsed) != 1) {
    return bad("host \"" + address.host +
               "\" is not an IPv4 address such as 127.0.0.1");
  }
  const std::optional<uint64_t> number = ParseSeq(port);
  if (!number || *number > 65535) {
    return bad("port \"" + port + "\" is not a number from 0 to 65535");
  }
  address.port = static_cast<int>(*number);
  return address;
}

class WebServer::Impl {
 public:
  Impl(std::shared_ptr<MapFeed> feed, WebOptions options)
      : feed_(std::move(feed)), options_(std::move(options)) {
    // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a
    // second server on a port in use binds too and steals half its
    // connections instead of being refused.
    server_.set_socket_options([](socket_t sock) {
      const int yes = 1;
      setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });
    const HttpAddress& a = options_.address;
    port_ = a.port == 0 ? server_.bind_to_any_port(a.host)
                        : (server_.bind_to_port(a.host, a.port) ? a.port : -1);
    if (port_ <= 0) {
      throw Error(ErrorCode::kBadValue, "--http",
                  "cannot listen on " + a.host + ":" + std::to_string(a.port) +
                      " (in use, or not an address of this host)");
    }
    Route();
  }

  ~Impl() { Stop(); }

  int port() const { return port_; }
  const std::string& host() const { return options_.address.host; }

  // Returns once the server accepts connections, so that a Stop right
  // after it cannot come before the listener runs (and miss it).
  void Start() {
    if (thread_.joinable()) return;
    thread_ = std::thread([this] {
      server_.listen_after_bind();
      listen_done_ = true;
    });
    while (!server_.is_running() && !listen_done_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  void Stop() {
    stopping_ = true;
    server_.stop();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void Route() {
    server_.Get("/", [](const httplib::Request&, httplib::Response& res) {
      NoStore(res);
      res.set_content(kPageHtml, "text/html; charset=utf-8");
    });
    server_.Get("/plan.svg", [this](const httplib::Request&,
                                    httplib::Response& res) {
      NoStore(res);
      res.set_content(RenderSvg(feed_->Current().plan), "image/svg+xml");
    });
    server_.Get("/state.json", [this](const httplib::Request&,
                                      httplib::Response& res) {
      const FeedState state = feed_->Current();
      if (!state.ready) {
        SendError(res, 503, "the map is not grounded yet");
        return;
      }
      NoStore(res);
      res.set_content(StateJson(state, bool(options_.navmap)),
                      "application/json");
    });
    server_.Get("/navmap.json", [this](const httplib::Request&,
                                       httplib::Response& res) {
      ServeNavmap(res);
    });
    server_.Get("/events", [this](const httplib::Request& req,
                                  httplib::Response& res) {
      ServeEvents(req, res);
    });
  }

  void ServeNavmap(httplib::Response& res) {
    if (!options_.navmap) {
      SendError(res, 404, "no navigation map provider");
      return;
    }
    const std::optional<maps::OccupancyGrid> grid = options_.navmap();
    if (!grid) {
      SendError(res, 404, "no navigation map yet");
      return;
    }
    try {
      const std::string json = NavmapJson(*grid);
      NoStore(res);
      res.set_content(json, "application/json");
    } catch (const Error& e) {
      SendError(res, 500, e.info().message);
    }
  }

  // Streams the batches after `since` (the query parameter, else the
  // Last-Event-ID header of a reconnecting EventSource, else the present).
  void ServeEvents(const httplib::Request& req, httplib::Response& res) {
    std::optional<uint64_t> since;
    std::string given;
    if (req.has_param("since")) {
      given = req.get_param_value("since");
    } else if (req.has_header("Last-Event-ID")) {
      given = req.get_header_value("Last-Event-ID");
    }
    if (!given.empty() || req.has_param("since")) {
      since = ParseSeq(given);
      if (!since) {
        SendError(res, 400, "since is not a seq (a whole number)");
        return;
      }
    } else {
      since = feed_->Current().seq;
    }
    if (streams_.fetch_add(1) >= options_.max_event_streams) {
      streams_.fetch_sub(1);
      SendError(res, 503, "too many event streams");
      return;
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    struct Stream {
      uint64_t seq;
      bool opened = false;
      std::chrono::steady_clock::time_point last_write;
    };
    auto stream = std::make_shared<Stream>();
    stream->seq = *since;
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, stream](size_t, httplib::DataSink& sink) {
          return Pump(*stream, sink);
        },
        [this](bool) { streams_.fetch_sub(1); });
  }

  template <typename Stream>
  bool Pump(Stream& stream, httplib::DataSink& sink) {
    const auto now = std::chrono::steady_clock::now();
    if (!stream.opened) {
      stream.opened = true;
      stream.last_write = now;
      const std::string hello = "retry: 1000\n: semap " +
                                std::to_string(stream.seq) + "\n\n";
      return sink.write(hello.data(), hello.size());
    }
    if (stopping_) {
      sink.done();
      return true;
    }
    const FeedEvents got = feed_->After(stream.seq, kEventWait);
    if (got.closed || stopping_) {
      sink.done();
      return true;
    }
    std::string out;
    if (got.gap) {
      // The page reloads the state and reconnects from its seq.
      out = FormatSseMessage("reset", "", {"{}"});
      if (!sink.write(out.data(), out.size())) return false;
      sink.done();
      return true;
    }
    for (const auto& event : got.events) {
      out += FormatFeedEvent(*event);
      stream.seq = event->seq;
    }
    if (out.empty() && now - stream.last_write >= kKeepAlive) {
      out = ": keep-alive\n\n";
    }
    if (out.empty()) return true;
    stream.last_write = now;
    return sink.write(out.data(), out.size());
  }

  std::shared_ptr<MapFeed> feed_;
  WebOptions options_;
  httplib::Server server_;
  int port_ = -1;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> listen_done_{false};
  std::atomic<int> streams_{0};
};

WebServer::WebServer(std::shared_ptr<MapFeed> feed, WebOptions options)
    : impl_(std::make_unique<Impl>(std::move(feed), std::move(options))) {}

WebServer::~WebServer() = default;

int WebServer::port() const { return impl_->port(); }

std::string WebServer::url() const {
  return "http://" + impl_->host() + ":" + std::to_string(impl_->port()) + "/";
}

void WebServer::Start() { impl_->Start(); }

void WebServer::Stop() { impl_->Stop(); }

}  // namespace semap::web
