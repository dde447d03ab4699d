// SPDX-License-Identifier: Apache-2.0
// `semap history STORE`: the intervals during which facts held, from a
// store's fact history (store/store.h), filtered by relation, subject,
// object and time; with their durations and, in text, the total.
// `semap facts STORE`: the map a store holds, reopened exactly as semapd
// would reopen it (latest snapshot, then the later batches replayed and
// checked), as its current facts.
#include "apps/semap/store_command.h"

#include <CLI/CLI.hpp>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/semap/check_command.h"
#include "store/store.h"

namespace semap::apps {
namespace {

struct HistoryArgs {
  std::string store;
  store::HistoryQuery query;
  std::optional<double> at;
  std::vector<double> between;
  std::optional<uint64_t> at_seq;
  bool json = false;
};

std::string Num(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string FactText(const store::Interval& i) {
  std::string s = i.rel + "(" + i.subject;
  if (!i.object.empty()) s += ", " + i.object;
  s += ")";
  if (!i.label.empty()) s += " " + i.label;
  return s;
}

std::string End(std::optional<uint64_t> seq, std::optional<double> t,
                const char* none) {
  if (!seq) return none;
  return "seq " + std::to_string(*seq) + (t ? " (t " + Num(*t) + ")" : "");
}

int RunHistory(HistoryArgs& a) {
  if (a.at) a.query.at = a.at;
  if (!a.between.empty()) {
    a.query.from = a.between[0];
    a.query.to = a.between[1];
  }
  if (a.at_seq) a.query.at_seq = a.at_seq;
  const store::Store s = store::OpenForReading(a.store);
  const std::optional<double> now = s.last_time();
  const std::vector<store::Interval> rows = s.History(a.query);
  std::string out;
  double total = 0.0;
  size_t timed = 0;
  for (const store::Interval& i : rows) {
    const std::optional<double> d = store::IntervalDuration(i, now);
    if (d) {
      total += *d;
      ++timed;
    }
    if (a.json) {
      out += store::IntervalToJson(i, now) + "\n";
      continue;
    }
    out += FactText(i);
    if (i.value) out += " value " + Num(*i.value);
    out += ": from " +
           (i.from_seq == 0 ? std::string("the scene (seq 0)")
                            : End(i.from_seq, i.t_from, ""));
    out += " to " + End(i.to_seq, i.t_to, "now");
    if (d) out += ", " + Num(*d) + " s";
    out += "\n";
  }
  if (!a.json) {
    out += std::to_string(rows.size()) + " interval" +
           (rows.size() == 1 ? "" : "s");
    if (timed > 0) out += ", " + Num(total) + " s in all";
    out += " (store at seq " + std::to_string(s.seq()) + ")\n";
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
  FlushStdout("history");
  return kExitOk;
}

struct FactsArgs {
  std::string store;
  bool quiet = false;
};

int RunFacts(const FactsArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  store::Opened opened = store::OpenStore(a.store);
  const double ms = std::chrono::duration<double, std::milli>(
                        std::chrono::steady_clock::now() - start)
                        .count();
  const uint64_t seq = opened.map.engine().seq();
  std::string out;
  for (ChangeLine line : opened.map.InitialGrounding().changes) {
    line.seq = seq;
    out += FormatChangeLine(line);
    out += '\n';
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
  FlushStdout("facts");
  if (!a.quiet) {
    std::fprintf(stderr,
                 "semap facts: %s at seq %llu (snapshot at seq %llu, %llu "
                 "batches replayed) in %.1f ms\n",
                 a.store.c_str(), static_cast<unsigned long long>(seq),
                 static_cast<unsigned long long>(opened.snapshot_seq),
                 static_cast<unsigned long long>(opened.replayed), ms);
  }
  return kExitOk;
}

}  // namespace

void AddStoreCommands(CLI::App& app) {
  auto h = std::make_shared<HistoryArgs>();
  CLI::App* hist = app.add_subcommand(
      "history", "When facts held: intervals from a store's fact history");
  hist->add_option("STORE", h->store, "Store file (semapd/replay --store)")
      ->required();
  hist->add_option("--rel", h->query.rel, "Relation (spec or derived)");
  hist->add_option("--subject", h->query.subject, "Subject instance");
  hist->add_option("--object", h->query.object, "Object instance");
  auto* at = hist->add_option("--at", h->at, "Intervals holding at time T");
  auto* between = hist->add_option("--between", h->between,
                                   "Intervals overlapping [T1, T2]")
                      ->expected(2);
  auto* at_seq = hist->add_option("--at-seq", h->at_seq,
                                  "Intervals holding after batch N");
  at->excludes(between)->excludes(at_seq);
  between->excludes(at_seq);
  hist->add_flag("--open", h->query.open_only, "Only intervals that still hold");
  hist->add_flag("--last", h->query.last_only,
                 "Per fact, only its latest interval");
  hist->add_flag("--json", h->json, "One JSON object per interval");
  hist->callback([h] {
    const int status = RunReportingErrors("history", h->store, nullptr,
                                          [h] { return RunHistory(*h); });
    if (status != kExitOk) throw CLI::RuntimeError(status);
  });

  auto f = std::make_shared<FactsArgs>();
  CLI::App* facts = app.add_subcommand(
      "facts", "Reopen a store and print the current facts of its map");
  facts->add_option("STORE", f->store, "Store file")->required();
  facts->add_flag("--quiet", f->quiet, "No summary on stderr");
  facts->callback([f] {
    const int status = RunReportingErrors("facts", f->store, nullptr,
                                          [f] { return RunFacts(*f); });
    if (status != kExitOk) throw CLI::RuntimeError(status);
  });
}

}  // namespace semap::apps
