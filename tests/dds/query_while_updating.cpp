// SPDX-License-Identifier: Apache-2.0
// semap-dds-query-while-updating: the DDS test that a long query does not
// hold up updates (dds_test.sh mode query_concurrent). Against a running
// semapd on the office scene it moves mug_fig11 one metre further out per
// pose sample (one batch, one seq each), asks a Mug x `*` body distance
// query (seconds of work) from a second thread and keeps publishing, waiting for each pose's
// Status seq, until the reply arrives. It then checks, by order only:
//   - Status seq advanced past the reply's seq at least kMinAdvances times
//     before the reply arrived (the update loop ran while the query did);
//   - the reply equals the same query run here on the world after exactly
//     that many of the poses (an engine over the same scene: the reply is
//     the answer of one consistent seq);
//   - a query asked after the last Status answers at that last seq.
// Prints one summary line; exits 1 with the reason on a failure.
// Usage: semap-dds-query-while-updating SCENE --topic-prefix P
#include <array>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/common/error.h"
#include "core/query/query.h"
#include "core/query/query_options.h"
#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "dds/client.h"
#include "incremental/engine.h"

namespace {

using semap::dds::DaemonStatus;
using semap::dds::QueryAnswer;

constexpr int kTimeoutMs = 60000;
constexpr int kWarmup = 5;         // poses before the long query
constexpr int kMaxPoses = 200000;  // a bound on the loop, never reached
constexpr int kMinAdvances = 5;
const char* const kMover = "mug_fig11";

std::array<double, 3> PoseOf(int i) { return {100.0 + i, 1.4598, 0.75}; }

[[noreturn]] void Fail(const std::string& why) {
  std::fprintf(stderr, "query_while_updating: FAIL: %s\n", why.c_str());
  std::exit(1);
}

semap::QueryOptions LongQuery() {
  semap::QueryOptions q;
  q.test = "min_distance";
  q.subject = "Mug";
  q.object = "*";
  q.geometry = "body";
  q.sort = "desc";
  q.limit = "20";
  return q;
}

semap::QueryOptions ShortQuery() {
  semap::QueryOptions q;
  q.test = "min_distance";
  q.subject = kMover;
  q.object = "Table";
  q.sort = "asc";
  q.limit = "3";
  return q;
}

// The query on the scene's world after poses 1..seq, as semapd applies
// them (one batch each, every spec, so `bind` reparents as in semapd).
std::vector<semap::dds::QueryRowValue> LocalAnswer(
    const semap::SceneDescription& scene, const semap::QueryOptions& options,
    uint64_t seq) {
  semap::incremental::Engine engine(semap::BuildWorld(scene), scene.relations);
  for (uint64_t i = 1; i <= seq; ++i) {
    semap::incremental::PoseValue p;
    p.xyz = PoseOf(static_cast<int>(i));
    p.quat = std::array<double, 4>{0, 0, 0, 1};
    auto r = engine.Apply(semap::incremental::UpdateBatch().Pose(kMover, p));
    if (!r) Fail("local engine: " + r.errors().front().ToString());
  }
  const semap::World& world = engine.world();
  const auto parsed = semap::ParseQueryOptions(world, options,
                                               semap::OptionNames::kFields);
  std::vector<semap::dds::QueryRowValue> out;
  for (const semap::PairFact& f :
       semap::RunQuery(world, std::get<semap::Query>(parsed))) {
    out.push_back({semap::PartyName(world, f.subject),
                   semap::PartyName(world, f.object), f.value, f.label});
  }
  return out;
}

void ExpectRows(const QueryAnswer& got,
                const std::vector<semap::dds::QueryRowValue>& want,
                const std::string& what) {
  if (!got.ok) Fail(what + ": ok=false: " + got.error);
  if (got.rows.size() != want.size()) {
    Fail(what + ": " + std::to_string(got.rows.size()) + " rows, expected " +
         std::to_string(want.size()) + " at seq " + std::to_string(got.seq));
  }
  for (size_t i = 0; i < want.size(); ++i) {
    const auto& g = got.rows[i];
    const auto& w = want[i];
    if (g.subject != w.subject || g.object != w.object || g.value != w.value ||
        g.label != w.label) {
      Fail(what + ": row " + std::to_string(i) + " is " + g.subject + " " +
           g.object + " " + std::to_string(g.value.value_or(-1)) +
           ", expected " + w.subject + " " + w.object + " " +
           std::to_string(w.value.value_or(-1)) + " at seq " +
           std::to_string(got.seq));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 || std::string(argv[2]) != "--topic-prefix") {
    std::fprintf(stderr, "usage: %s SCENE --topic-prefix P\n", argv[0]);
    return 2;
  }
  try {
    const semap::SceneDescription scene = semap::LoadScene(argv[1]);
    semap::dds::Endpoint ep;
    ep.topic_prefix = argv[3];
    semap::dds::UpdatePublisher pub(ep);
    semap::dds::ChangeSubscriber sub(ep);
    semap::dds::QueryClient client(ep);
    if (!pub.WaitForDaemon(kTimeoutMs) || !sub.WaitForDaemon(kTimeoutMs) ||
        !client.WaitForDaemon(kTimeoutMs)) {
      Fail("semapd not found");
    }
    // Publishes pose i and waits for the Status of its batch.
    auto step = [&](int i) -> uint64_t {
      pub.PublishPose(kMover, PoseOf(i), {0, 0, 0, 1});
      const auto give_up = std::chrono::steady_clock::now() +
                           std::chrono::milliseconds(kTimeoutMs);
      for (;;) {
        sub.Take(2000);
        const std::optional<DaemonStatus> st = sub.Status();
        if (st && st->rejected > 0) Fail("a pose was rejected: " + st->last_error);
        if (st && st->seq >= static_cast<uint64_t>(i)) return st->seq;
        if (std::chrono::steady_clock::now() > give_up) {
          Fail("no Status for pose " + std::to_string(i));
        }
      }
    };
    int i = 0;
    while (i < kWarmup) step(++i);

    std::atomic<bool> done{false};
    std::optional<QueryAnswer> answer;
    std::thread asker([&] {
      answer = client.Ask(LongQuery(), 10 * kTimeoutMs);
      done.store(true);
    });
    // (seq seen, whether the reply had arrived when it was seen)
    std::vector<std::pair<uint64_t, bool>> seen;
    while (i < kMaxPoses) {
      const uint64_t seq = step(++i);
      const bool replied = done.load();
      seen.emplace_back(seq, replied);
      if (replied) break;
    }
    asker.join();
    if (!answer) Fail("no reply to the long query");
    if (!answer->ok) Fail("long query: " + answer->error);
    const uint64_t s = answer->seq;
    if (s < static_cast<uint64_t>(kWarmup)) {
      Fail("reply at seq " + std::to_string(s) + ", before the " +
           std::to_string(kWarmup) + " poses published before it");
    }
    int advances = 0;
    for (const auto& [seq, replied] : seen) {
      if (!replied && seq > s) ++advances;
    }
    if (advances < kMinAdvances) {
      Fail("only " + std::to_string(advances) +
           " Status seqs past the reply's seq " + std::to_string(s) +
           " arrived before the reply (updates waited for the query)");
    }
    ExpectRows(*answer, LocalAnswer(scene, LongQuery(), s), "long query");

    // Asked after the last Status: answered on the last batch's world.
    const uint64_t last = seen.back().first;
    const std::optional<QueryAnswer> after = client.Ask(ShortQuery(), kTimeoutMs);
    if (!after) Fail("no reply to the short query");
    if (after->seq != last) {
      Fail("short query answered at seq " + std::to_string(after->seq) +
           ", the last Status was seq " + std::to_string(last));
    }
    ExpectRows(*after, LocalAnswer(scene, ShortQuery(), last), "short query");
    std::printf("query_concurrent: long query answered at seq %llu with %zu "
                "rows equal to the local answer at that seq; %d batches "
                "applied and published while it ran (seq %llu when it "
                "arrived); a query after seq %llu answered at it\n",
                static_cast<unsigned long long>(s), answer->rows.size(),
                advances, static_cast<unsigned long long>(seen.back().first),
                static_cast<unsigned long long>(last));
  } catch (const semap::Error& e) {
    Fail(e.info().ToString());
  }
  return 0;
}
