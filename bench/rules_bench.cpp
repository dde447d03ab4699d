// SPDX-License-Identifier: Apache-2.0
// The rule evaluator's benchmarks (docs/rules.md, "Performance"): an
// office-like fact set of n objects (rooms, desks, chairs, monitors, PCs,
// mugs, people; six base relations) under ten rules (the DESIGN section 8
// examples plus a count, a min and a value threshold), and one base fact
// changing per batch:
//   BM_ValueNoDerivedChange  a mug-chair distance that is not the mug's
//                            nearest moves between 2.0 and 2.1 m: three
//                            value rules and the min group are re-checked,
//                            nothing derived changes;
//   BM_ValueOneDerivedChange the same distance moves between 2.0 and 0.8 m:
//                            mug_near_chair(m, c) starts or stops holding;
//   BM_PersonSitsDown        person_on(p, c) added and removed: occupied(d)
//                            and free_desk(d, r) flip (negation);
//   BM_MugLeavesRoom         a desk leaves its room and comes back: in_room
//                            of the desk and of everything stacked on it
//                            (recursion), Office and free_desk flip;
//   BM_InitialEvaluation     AddInstance + Apply of every fact + Commit.
// Each batch benchmark times every iteration (steady clock and the thread's
// CPU clock around Apply + Commit) and reports p50_us and p99_us (wall) and
// p50_cpu_us and p99_cpu_us, plus the baseline measured
// in the same run: the same evaluator re-run from scratch on the same facts
// (scratch_us / scratch_cpu_us, the better of two runs, destruction not
// included), and the ratios x_vs_scratch = scratch_us / p50_us and
// x_vs_scratch_cpu = scratch_cpu_us / p50_cpu_us.
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rules/evaluator.h"
#include "rules/program.h"

namespace semap::rules {
namespace {

using Clock = std::chrono::steady_clock;

// The calling thread's CPU time in microseconds: the figure that holds on a
// machine shared with other work.
double CpuMicros() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 +
         static_cast<double>(ts.tv_nsec) * 1e-3;
}

Schema OfficeSchema() {
  Schema s;
  s.taxonomy = {{"Object", ""},
                {"Furniture", "Object"},
                {"Table", "Furniture"},
                {"DeskTable", "Table"},
                {"OfficeDesk", "DeskTable"},
                {"Seat", "Furniture"},
                {"Chair", "Seat"},
                {"OfficeChair", "Chair"},
                {"Device", "Object"},
                {"PC", "Device"},
                {"Monitor", "Device"},
                {"Container", "Object"},
                {"Mug", "Container"},
                {"Person", "Object"},
                {"Room", ""},
                {"Office", "Room"},
                {"ComputerLab", "Room"},
                {"Corridor", "Room"}};
  s.relations = {"object_in_room",   "object_on_table", "chair_near_table",
                 "monitor_on_table", "person_on",       "object_near"};
  return s;
}

std::vector<RuleText> OfficeRules() {
  std::vector<std::string> t = {
      "Office(r) :- Room(r), object_in_room(d, r), DeskTable(d), not "
      "ComputerLab(r).",
      "ComputerLab(r) :- Room(r), count(p : object_in_room(p, r), PC(p)) >= 3.",
      "Workplace(d) :- DeskTable(d), chair_near_table(c, d), "
      "monitor_on_table(m, d).",
      "near_pair(a, b) :- object_near(a, b, v), v < 0.5, a != b.",
      "in_room(x, r) :- object_on_table(x, t), in_room(t, r).",
      "in_room(x, r) :- object_in_room(x, r).",
      "free_desk(d, r) :- in_room(d, r), DeskTable(d), not occupied(d).",
      "occupied(d) :- chair_near_table(c, d), person_on(p, c).",
      "mug_near_chair(m, c) :- object_near(m, c, v), Mug(m), Chair(c), v < "
      "1.0.",
      "nearest_chair(m, c) :- object_near(m, c, v), Mug(m), n = min(w, z : "
      "object_near(m, z, w), Chair(z)), v = n.",
  };
  std::vector<RuleText> out;
  for (size_t i = 0; i < t.size(); ++i)
    out.push_back({t[i], "bench rules[" + std::to_string(i) + "]"});
  return out;
}

struct Office {
  std::vector<std::pair<std::string, std::string>> instances;
  std::vector<BaseChange> facts;
  // The probes: a mug, a chair that is not its nearest, a person, a chair at
  // a desk, a desk with things stacked on it, and its room.
  std::string mug, far_chair, person, desk_chair, desk, room;
};

// n objects: per room ~50 objects: 5 desks, 5 chairs, 5 monitors, 2 PCs,
// 1 person, the rest mugs; monitors on desks, mugs on desks or on monitors.
Office MakeOffice(int n) {
  Office o;
  int rooms = std::max(2, n / 50);
  auto add = [&](const std::string& name, const std::string& cls) {
    o.instances.push_back({name, cls});
  };
  auto fact = [&](const char* rel, const std::string& a, const std::string& b,
                  Value v = {}) {
    o.facts.push_back({BaseChange::kAdd, rel, a, b, v});
  };
  int id = 0;
  for (int r = 0; r < rooms; ++r) {
    std::string room = "room_" + std::to_string(r);
    add(room, r % 7 == 6 ? "Corridor" : "Room");
    int per = n / rooms;
    std::vector<std::string> desks, chairs, monitors;
    for (int k = 0; k < 5; ++k) {
      std::string d = "desk_" + std::to_string(id),
                  c = "chair_" + std::to_string(id),
                  m = "monitor_" + std::to_string(id);
      ++id;
      add(d, "OfficeDesk");
      add(c, "OfficeChair");
      add(m, "Monitor");
      fact("object_in_room", d, room);
      fact("object_in_room", c, room);
      fact("object_in_room", m, room);
      fact("chair_near_table", c, d);
      fact("object_on_table", m, d);
      fact("monitor_on_table", m, d);
      desks.push_back(d);
      chairs.push_back(c);
      monitors.push_back(m);
    }
    int pcs = r % 4 == 3 ? 3 : 2;  // every fourth room is a computer lab
    for (int k = 0; k < pcs; ++k) {
      std::string p = "pc_" + std::to_string(id++);
      add(p, "PC");
      fact("object_in_room", p, room);
      fact("object_on_table", p, desks[k]);
    }
    std::string person = "person_" + std::to_string(id++);
    add(person, "Person");
    fact("object_in_room", person, room);
    if (r % 2 == 0) fact("person_on", person, chairs[0]);
    for (int k = 15 + pcs + 1; k < per; ++k) {
      std::string m = "mug_" + std::to_string(id++);
      add(m, "Mug");
      if (k % 3 == 0) {
        fact("object_on_table", m, monitors[k % 5]);
      } else {
        fact("object_on_table", m, desks[k % 5]);
      }
      // Two chairs near each mug: the nearest at 0.3..0.7 m, another at 2 m.
      fact("object_near", m, chairs[k % 5], 0.3 + 0.1 * (k % 5));
      fact("object_near", m, chairs[(k + 1) % 5], 2.0);
      if (o.mug.empty() && r == 1) {
        o.mug = m;
        o.far_chair = chairs[(k + 1) % 5];
      }
    }
    if (r == 1) {
      o.person = person;
      o.desk_chair = chairs[1];
      o.desk = desks[0];
      o.room = room;
    }
  }
  return o;
}

Evaluator Load(const Program& p, const Office& o) {
  Evaluator ev(p);
  for (const auto& [name, cls] : o.instances) ev.AddInstance(name, cls);
  for (const BaseChange& c : o.facts) ev.Apply(c);
  ev.Commit();
  return ev;
}

struct Times {
  double wall_us, cpu_us;
};

Times ScratchMicros(const Program& p, const Office& o) {
  double c0 = CpuMicros();
  auto t0 = Clock::now();
  auto ev = std::make_unique<Evaluator>(Load(p, o));
  auto t1 = Clock::now();
  double c1 = CpuMicros();
  benchmark::DoNotOptimize(ev);
  return {std::chrono::duration<double, std::micro>(t1 - t0).count(), c1 - c0};
}

struct Fixture {
  Program program;
  Office office;
  std::unique_ptr<Evaluator> ev;
  double scratch_us = 0, scratch_cpu_us = 0;
};

Fixture& Get(int n) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& f = cache[n];
  if (!f) {
    Program p = Compile(OfficeRules(), OfficeSchema());
    f = std::make_unique<Fixture>(Fixture{p, MakeOffice(n), nullptr, 0, 0});
    f->ev = std::make_unique<Evaluator>(Load(f->program, f->office));
    // The baseline: the best of two from-scratch evaluations.
    Times a = ScratchMicros(f->program, f->office),
          b = ScratchMicros(f->program, f->office);
    f->scratch_us = std::min(a.wall_us, b.wall_us);
    f->scratch_cpu_us = std::min(a.cpu_us, b.cpu_us);
  }
  return *f;
}

// Runs `step(i)` (one Apply batch) + Commit per iteration, timing each.
template <class Step>
void RunBatches(benchmark::State& state, Fixture& f, Step step,
                size_t expect_changes) {
  std::vector<double> us, cpu;
  size_t changes = 0, i = 0;
  for (auto _ : state) {
    double c0 = CpuMicros();
    auto t0 = Clock::now();
    step(i++);
    std::vector<DerivedChange> c = f.ev->Commit();
    auto t1 = Clock::now();
    double c1 = CpuMicros();
    changes += c.size();
    benchmark::DoNotOptimize(c);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    cpu.push_back(c1 - c0);
  }
  auto pct = [](std::vector<double>& v, size_t q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, v.size() * q / 100)];
  };
  double p50 = pct(us, 50), p99 = pct(us, 99), p50_cpu = pct(cpu, 50),
         p99_cpu = pct(cpu, 99);
  state.counters["p50_us"] = p50;
  state.counters["p99_us"] = p99;
  state.counters["p50_cpu_us"] = p50_cpu;
  state.counters["p99_cpu_us"] = p99_cpu;
  state.counters["scratch_us"] = f.scratch_us;
  state.counters["scratch_cpu_us"] = f.scratch_cpu_us;
  state.counters["x_vs_scratch"] = f.scratch_us / p50;
  state.counters["x_vs_scratch_cpu"] = f.scratch_cpu_us / p50_cpu;
  state.counters["changes_per_batch"] =
      static_cast<double>(changes) / static_cast<double>(i);
  if (changes != expect_changes * i)
    state.SkipWithError("unexpected number of derived changes");
}

void BM_ValueNoDerivedChange(benchmark::State& state) {
  Fixture& f = Get(static_cast<int>(state.range(0)));
  RunBatches(
      state, f,
      [&](size_t i) {
        f.ev->Apply({BaseChange::kChange, "object_near", f.office.mug,
                     f.office.far_chair, i % 2 == 0 ? 2.1 : 2.0});
      },
      0);
}

void BM_ValueOneDerivedChange(benchmark::State& state) {
  Fixture& f = Get(static_cast<int>(state.range(0)));
  RunBatches(
      state, f,
      [&](size_t i) {
        f.ev->Apply({BaseChange::kChange, "object_near", f.office.mug,
                     f.office.far_chair, i % 2 == 0 ? 0.8 : 2.0});
      },
      1);
  f.ev->Apply({BaseChange::kChange, "object_near", f.office.mug,
               f.office.far_chair, 2.0});
  f.ev->Commit();
}

void BM_PersonSitsDown(benchmark::State& state) {
  Fixture& f = Get(static_cast<int>(state.range(0)));
  RunBatches(
      state, f,
      [&](size_t i) {
        f.ev->Apply({i % 2 == 0 ? BaseChange::kAdd : BaseChange::kRemove,
                     "person_on",
                     f.office.person,
                     f.office.desk_chair,
                     {}});
      },
      2);
  f.ev->Apply({BaseChange::kRemove,
               "person_on",
               f.office.person,
               f.office.desk_chair,
               {}});
  f.ev->Commit();
}

void BM_MugLeavesRoom(benchmark::State& state) {
  Fixture& f = Get(static_cast<int>(state.range(0)));
  size_t changes = 0;
  {
    // Count the changes of one removal once, so RunBatches can check them.
    f.ev->Apply({BaseChange::kRemove,
                 "object_in_room",
                 f.office.desk,
                 f.office.room,
                 {}});
    changes = f.ev->Commit().size();
    f.ev->Apply(
        {BaseChange::kAdd, "object_in_room", f.office.desk, f.office.room, {}});
    f.ev->Commit();
  }
  RunBatches(
      state, f,
      [&](size_t i) {
        f.ev->Apply({i % 2 == 0 ? BaseChange::kRemove : BaseChange::kAdd,
                     "object_in_room",
                     f.office.desk,
                     f.office.room,
                     {}});
      },
      changes);
  f.ev->Apply(
      {BaseChange::kAdd, "object_in_room", f.office.desk, f.office.room, {}});
  f.ev->Commit();
}

void BM_InitialEvaluation(benchmark::State& state) {
  int n = static_cast<int>(state.range(0));
  Program p = Compile(OfficeRules(), OfficeSchema());
  Office o = MakeOffice(n);
  size_t facts = 0;
  double cpu_us = 0;
  int runs = 0;
  for (auto _ : state) {
    double c0 = CpuMicros();
    auto ev = std::make_unique<Evaluator>(Load(p, o));
    cpu_us += CpuMicros() - c0;
    ++runs;
    facts = ev->num_base_facts();
    benchmark::DoNotOptimize(ev);
    state.PauseTiming();  // destruction is not part of the evaluation
    ev.reset();
    state.ResumeTiming();
  }
  state.counters["base_facts"] = static_cast<double>(facts);
  state.counters["cpu_ms"] = cpu_us / 1000.0 / runs;
  state.counters["instances"] = static_cast<double>(o.instances.size());
}

BENCHMARK(BM_ValueNoDerivedChange)
    ->ArgName("n")
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000);
BENCHMARK(BM_ValueOneDerivedChange)
    ->ArgName("n")
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000);
BENCHMARK(BM_PersonSitsDown)->ArgName("n")->Arg(1000)->Arg(10000)->Arg(100000);
BENCHMARK(BM_MugLeavesRoom)->ArgName("n")->Arg(1000)->Arg(10000)->Arg(100000);
BENCHMARK(BM_InitialEvaluation)
    ->ArgName("n")
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semap::rules

BENCHMARK_MAIN();
