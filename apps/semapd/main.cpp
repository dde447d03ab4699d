// SPDX-License-Identifier: Apache-2.0
// semapd: the DDS daemon. Loads a scene, grounds its relations and keeps
// them true while pose, joint and object updates arrive over DDS (semap's
// topics and ROS 2's rt/tf, rt/tf_static, rt/joint_states), publishing the
// change stream, the current fact set and its Status. With --store, every
// accepted batch is recorded in an embedded store before it is published,
// and `semapd --store FILE` (no scene) comes back with the same world,
// facts and seq. With --security DIR, its participant authenticates as
// --identity (default semapd) and only participants whose permissions
// allow writing the update topics are matched. With --http HOST:PORT it
// also serves the live web view (web/web_server.h: the floor plan, the
// facts and their changes as they happen), fed by the daemon's observer.
// Stops cleanly on SIGINT / SIGTERM. Run it inside scripts/netns.sh.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "core/common/error.h"
#include "core/scene/scene.h"
#include "apps/semap/navmap_flags.h"
#include "apps/semap/store_flags.h"
#include "dds/daemon.h"
#include "store/store.h"
#include "web/map_feed.h"
#include "web/web_server.h"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void OnSignal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"semapd: keeps a semantic map's spatial relations true over DDS"};
  std::string scene_path;
  semap::dds::DaemonOptions options;
  bool no_ros = false;
  std::string store_path;
  semap::apps::StoreFlags store_flags;
  app.add_option("SCENE", scene_path,
                 "scene file (YAML or JSON); with --store, creates the store");
  app.add_option("--store", store_path,
                 "embedded store: created from SCENE, or reopened when no "
                 "SCENE is given");
  store_flags.Add(app);
  app.add_option("--domain", options.endpoint.domain, "DDS domain id");
  app.add_option("--coalesce-us", options.coalesce_us,
                 "apply samples arriving within U microseconds as one batch")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--topic-prefix", options.endpoint.topic_prefix,
                 "prefix of semap's topics (default semap/)");
  options.endpoint.identity = "semapd";
  app.add_option("--security", options.endpoint.security_dir,
                 "DDS Security directory (scripts/make-security.sh): "
                 "authenticated participants only, topics by permissions");
  app.add_option("--identity", options.endpoint.identity,
                 "identity in the --security directory")
      ->capture_default_str();
  app.add_option("--wait-subscribers", options.wait_subscribers,
                 "wait for N change subscribers before publishing seq 0");
  app.add_option("--wait-ms", options.wait_ms, "how long to wait for them");
  app.add_flag("--no-ros", no_ros,
               "do not subscribe rt/tf, rt/joint_states, the NavSatFix topic");
  app.add_option("--navsat-topic", options.navsat_topic,
                 "ROS name of the sensor_msgs/NavSatFix topic (frame_id: the "
                 "semap frame it moves)")
      ->capture_default_str();
  app.add_option("--query-max-pairs", options.query_max_pairs,
                 "refuse pair queries with more subject x object pairs "
                 "(0: no limit)")
      ->capture_default_str();
  app.add_flag("--markers", options.markers,
               "publish rviz2 markers on rt/semap/markers "
               "(visualization_msgs/MarkerArray)");
  app.add_option("--marker-spec", options.marker_specs,
                 "draw this spec's facts as lines too (repeatable; implies "
                 "--markers)");
  app.add_option("--viz-period-ms", options.viz_period_ms,
                 "at most one marker update per this many ms")
      ->check(CLI::Range(1, 60000))
      ->capture_default_str();
  app.add_option("--markers-full-period-ms", options.markers_full_period_ms,
                 "republish every marker this often, for late subscribers "
                 "(0: only at start)")
      ->check(CLI::Range(0, 3600000))
      ->capture_default_str();
  bool navmap = false;
  semap::apps::NavMapFlags map_flags;
  app.add_flag("--navmap", navmap,
               "publish the navigation map on rt/map (nav_msgs/OccupancyGrid, "
               "as nav2's map_server) and its changes on rt/map_updates");
  map_flags.Add(app, "map-");
  app.add_option("--map-period-ms", options.map_period_ms,
                 "republish rt/map at most this often while it changes")
      ->check(CLI::Range(1, 3600000))
      ->capture_default_str();
  app.add_option("--inject-kernel-failure", options.fail_evaluation,
                 "testing: the N-th pair evaluation after the initial "
                 "grounding throws")
      ->group("");
  std::string http;
  app.add_option("--http", http,
                 "serve the live web view on HOST:PORT, or PORT on "
                 "127.0.0.1 (0: any free port)")
      ->type_name("ADDRESS");
  CLI11_PARSE(app, argc, argv);
  options.ros = !no_ros;
  if (!options.marker_specs.empty()) options.markers = true;
  if (scene_path.empty() && store_path.empty()) {
    std::fprintf(stderr, "semapd: give a SCENE, a --store, or both\n");
    return 2;
  }

  if (navmap) {
    try {
      options.navmap = map_flags.Get();
    } catch (const semap::Error& e) {
      std::fprintf(stderr, "semapd: %s\n", e.info().ToString().c_str());
      return 2;
    }
  }

  // The web view binds before the (slow) scene is loaded, so a bad or busy
  // address fails at once; it serves once the map is grounded.
  auto live_daemon =
      std::make_shared<std::atomic<const semap::dds::Daemon*>>(nullptr);
  std::shared_ptr<semap::web::MapFeed> feed;
  std::unique_ptr<semap::web::WebServer> web;
  if (!http.empty()) {
    const auto address = semap::web::ParseHttpAddress(http);
    if (!address) {
      std::fprintf(stderr, "semapd: %s\n",
                   address.errors().front().ToString().c_str());
      return 2;
    }
    feed = std::make_shared<semap::web::MapFeed>();
    semap::web::WebOptions web_options;
    web_options.address = *address;
    if (options.navmap) {
      // The overlay reads the daemon's live map once there is a daemon.
      web_options.navmap =
          [live = live_daemon]() -> std::optional<semap::maps::OccupancyGrid> {
        const semap::dds::Daemon* d = live->load();
        return d ? d->navmap_grid(0) : std::nullopt;
      };
    }
    try {
      web = std::make_unique<semap::web::WebServer>(feed, web_options);
    } catch (const semap::Error& e) {
      std::fprintf(stderr, "semapd: %s\n", e.info().ToString().c_str());
      return 2;
    }
    options.observe = [feed](const semap::World& world,
                             const semap::incremental::UpdateBatch* batch,
                             const semap::incremental::ChangeSet& changes) {
      feed->Observe(world, batch, changes);
    };
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    std::optional<semap::dds::Daemon> daemon;
    // Destroyed before the daemon: the web view stops reading it first.
    struct StopWeb {
      semap::web::WebServer* web;
      std::shared_ptr<std::atomic<const semap::dds::Daemon*>> live;
      ~StopWeb() {
        if (web) web->Stop();
        live->store(nullptr);
      }
    } stop_web{web.get(), live_daemon};
    if (store_path.empty()) {
      daemon.emplace(semap::LoadScene(scene_path), options);
    } else {
      semap::store::Opened opened =
          scene_path.empty()
              ? semap::store::OpenStore(store_path, store_flags.Get())
              : semap::store::CreateStore(store_path, scene_path,
                                          store_flags.Get());
      std::fprintf(stderr,
                   "semapd: store %s at seq %llu (snapshot at seq %llu, %llu "
                   "batches replayed)\n",
                   store_path.c_str(),
                   static_cast<unsigned long long>(opened.map.engine().seq()),
                   static_cast<unsigned long long>(opened.snapshot_seq),
                   static_cast<unsigned long long>(opened.replayed));
      daemon.emplace(std::move(opened), options);
    }
    const std::string secure =
        options.endpoint.security_dir.empty()
            ? ""
            : ", DDS Security as " + options.endpoint.identity;
    std::fprintf(stderr, "semapd: serving %s on domain %u (prefix %s%s)\n",
                 scene_path.empty() ? store_path.c_str() : scene_path.c_str(),
                 options.endpoint.domain,
                 options.endpoint.topic_prefix.c_str(), secure.c_str());
    live_daemon->store(&*daemon);
    if (web) {
      web->Start();
      std::fprintf(stderr, "semapd: web view on %s\n", web->url().c_str());
    }
    daemon->Run(g_stop);
    if (web) web->Stop();
    live_daemon->store(nullptr);
    const semap::dds::DaemonCounters c = daemon->counters();
    std::fprintf(stderr,
                 "semapd: stopped: seq %llu, %llu samples, %llu coalesced, "
                 "%llu applied, %llu rejected, %llu ignored, %llu changes, "
                 "%llu write errors, %llu queries (%llu failed), %llu "
                 "markers, %llu map cells\n",
                 static_cast<unsigned long long>(c.seq),
                 static_cast<unsigned long long>(c.samples),
                 static_cast<unsigned long long>(c.coalesced),
                 static_cast<unsigned long long>(c.applied),
                 static_cast<unsigned long long>(c.rejected),
                 static_cast<unsigned long long>(c.ignored),
                 static_cast<unsigned long long>(c.changes),
                 static_cast<unsigned long long>(c.write_errors),
                 static_cast<unsigned long long>(c.queries),
                 static_cast<unsigned long long>(c.query_errors),
                 static_cast<unsigned long long>(c.markers),
                 static_cast<unsigned long long>(c.map_cells));
  } catch (const semap::Error& e) {
    std::fprintf(stderr, "semapd: %s\n", e.info().ToString().c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "semapd: %s\n", e.what());
    return 1;
  }
  return 0;
}
