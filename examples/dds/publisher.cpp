// SPDX-License-Identifier: Apache-2.0
// semap-dds-pub: feeds semapd over DDS. Subcommands:
//   replay FILE [--rate HZ]      every update of an update-stream file
//   office [--rate HZ]           a person carries mug_fig11 from desk_fig11
//                                to a shelf board; a robot box drives along
//                                the corridor and leaves
//   pose FRAME x y z qx qy qz qw (numbers may be "nan")
//   add NAME MODEL x y z | remove NAME
//   tf PARENT CHILD x y z qx qy qz qw [--static]   (ROS 2 rt/tf)
//   joint-state NAME=POS...                        (ROS 2 rt/joint_states)
//   joint-states FILE [--rate HZ]  every joints line of an update-stream
//                                file as one JointState (names
//                                instance/joint) on rt/joint_states
//   navsat-fix FRAME LAT LON ALT [--status S] [--subscribers N]
//                                one ROS 2 NavSatFix on rt/fix (ALT may be
//                                "nan": no altitude), once N readers
//                                (default 1) matched
// Waits for the daemon's readers first and for acknowledgements at the end.
// With --security DIR --identity NAME it joins a secured domain as NAME
// (dds/README.md, Security). Run it inside scripts/netns.sh.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/common/error.h"
#include "examples/dds/endpoint_flags.h"
#include "dds/client.h"
#include "incremental/update_batch.h"

namespace {

using semap::dds::Endpoint;
using semap::dds::UpdatePublisher;

void Pace(double rate_hz) {
  if (rate_hz > 0) {
    std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / rate_hz));
  }
}

std::array<double, 4> Yaw(double yaw) {
  return {0, 0, std::sin(yaw / 2), std::cos(yaw / 2)};
}

// The office story (examples/office/office.yaml): mug_fig11 stands on
// desk_fig11; a person lifts it, walks to shelf_3 and puts it on board_2
// (top at z 0.94); meanwhile a robot (a `bin` box) drives through rooms.
void Office(UpdatePublisher& pub, double rate) {
  const std::array<double, 3> start{1.2174, 1.4598, 0.75};
  const std::array<double, 3> shelf{2.99, 2.574, 0.94};
  const double yaw0 = -0.8413;
  semap::incremental::UpdateBatch add;
  add.Add("robot_box", "bin", "map",
          semap::Transform(Eigen::Translation3d(1.0, 0.5, 0.0)));
  pub.Publish(add);
  Pace(rate);
  const int steps = 40;
  for (int i = 0; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    std::array<double, 3> p;
    if (s < 0.15) {  // lift
      const double u = s / 0.15;
      p = {start[0], start[1], start[2] + 0.3 * u};
    } else if (s < 0.85) {  // carry at 1.05 m
      const double u = (s - 0.15) / 0.7;
      p = {start[0] + (shelf[0] - start[0]) * u,
           start[1] + (shelf[1] - start[1]) * u, 1.05};
    } else {  // put down on the board
      const double u = (s - 0.85) / 0.15;
      p = {shelf[0], shelf[1], 1.05 + (shelf[2] - 1.05) * u};
    }
    pub.PublishPose("mug_fig11", p, Yaw(yaw0));
    // The robot box drives +x along y = 0.5, 0.25 m per step.
    pub.PublishPose("robot_box", {1.0 + 0.25 * i, 0.5, 0.0}, Yaw(0.0));
    Pace(rate);
  }
  semap::incremental::UpdateBatch rm;
  rm.Remove("robot_box");
  pub.Publish(rm);
}

}  // namespace

// Publishes every joints line of the update-stream file `path` as one
// JointState named instance/joint, paced by `rate`. False (with a message)
// when the file cannot be read or parsed.
bool PublishJointStates(semap::dds::RosPublisher& ros, const std::string& path,
                        double rate) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "semap-dds-pub: cannot open %s\n", path.c_str());
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  auto batches = semap::incremental::ParseUpdateStream(ss.str());
  if (!batches) {
    std::fprintf(stderr, "semap-dds-pub: %s\n",
                 batches.errors().front().ToString().c_str());
    return false;
  }
  for (const auto& batch : *batches) {
    for (const auto& u : batch.updates) {
      const auto* j = std::get_if<semap::incremental::JointsUpdate>(&u.op);
      if (j == nullptr) continue;
      std::vector<std::string> names;
      std::vector<double> pos;
      for (const auto& [name, q] : j->positions) {
        names.push_back(j->instance + "/" + name);
        pos.push_back(q);
      }
      ros.PublishJointState(names, pos);
      Pace(rate);
    }
  }
  return true;
}

int main(int argc, char** argv) {
  CLI::App app{"semap-dds-pub: publishes updates to semapd"};
  app.require_subcommand(1);
  Endpoint ep;
  double rate = 0;
  int wait_ms = 10000;
  semap::examples::AddEndpointFlags(app, ep);
  app.add_option("--rate", rate, "samples (or office steps) per second");
  app.add_option("--wait-ms", wait_ms, "how long to wait for semapd");

  std::string file;
  auto* replay = app.add_subcommand("replay", "publish an update-stream file");
  replay->add_option("FILE", file)->required();
  auto* office = app.add_subcommand("office", "the office story");
  std::vector<std::string> args;
  auto* pose = app.add_subcommand("pose", "one PoseUpdate");
  pose->add_option("ARGS", args)->expected(8)->required();
  auto* addc = app.add_subcommand("add", "add an instance");
  addc->add_option("ARGS", args)->expected(5)->required();
  auto* rmc = app.add_subcommand("remove", "remove an instance");
  rmc->add_option("NAME", args)->expected(1)->required();
  bool is_static = false;
  auto* tf = app.add_subcommand("tf", "one ROS 2 TFMessage");
  tf->add_option("ARGS", args)->expected(9)->required();
  tf->add_flag("--static", is_static, "publish on rt/tf_static");
  auto* js = app.add_subcommand("joint-state", "one ROS 2 JointState");
  js->add_option("NAME=POS", args)->required();
  auto* jss = app.add_subcommand(
      "joint-states", "the joints lines of an update-stream file as ROS 2 "
                      "JointStates");
  jss->add_option("FILE", file)->required();
  int fix_status = 0;
  auto* nsf = app.add_subcommand("navsat-fix", "one ROS 2 NavSatFix on rt/fix");
  nsf->add_option("ARGS", args)->expected(4)->required();
  nsf->add_option("--status", fix_status,
                  "NavSatStatus.status (-1 no fix, 0 fix, 1 SBAS, 2 GBAS)");
  int fix_readers = 1;
  nsf->add_option("--subscribers", fix_readers,
                  "wait for this many readers of rt/fix (semapd and others)");
  CLI11_PARSE(app, argc, argv);

  try {
    auto num = [&](size_t i) { return std::stod(args.at(i)); };
    if (*tf || *js || *jss || *nsf) {
      semap::dds::RosPublisher ros(ep);
      if (!(*nsf ? ros.WaitForNavSatSubscribers(wait_ms, fix_readers)
                 : ros.WaitForSubscribers(wait_ms))) {
        std::fprintf(stderr, "semap-dds-pub: no subscriber on rt/ topics\n");
        return 1;
      }
      if (*nsf || *js || *jss) {
        // semapd reads rt/joint_states and rt/fix best-effort: a sample
        // sent before its reader matched this writer (discovery runs both
        // ways) is lost, so give the reader time to match too.
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
      }
      if (*nsf) {
        ros.PublishNavSatFix(args[0], num(1), num(2), num(3), fix_status);
      } else if (*jss) {
        if (!PublishJointStates(ros, file, rate)) return 1;
      } else if (*tf) {
        ros.PublishTf({{args[0], args[1], {num(2), num(3), num(4)},
                        {num(5), num(6), num(7), num(8)}}},
                      is_static);
      } else {
        std::vector<std::string> names;
        std::vector<double> pos;
        for (const std::string& a : args) {
          const size_t eq = a.find('=');
          names.push_back(a.substr(0, eq));
          pos.push_back(eq == std::string::npos ? 0.0
                                                : std::stod(a.substr(eq + 1)));
        }
        ros.PublishJointState(names, pos);
      }
      ros.WaitForAcks(wait_ms);
      return 0;
    }
    UpdatePublisher pub(ep);
    if (!pub.WaitForDaemon(wait_ms)) {
      std::fprintf(stderr, "semap-dds-pub: semapd not found (prefix %s)\n",
                   ep.topic_prefix.c_str());
      return 1;
    }
    if (*replay) {
      std::ifstream in(file);
      if (!in) {
        std::fprintf(stderr, "semap-dds-pub: cannot open %s\n", file.c_str());
        return 1;
      }
      std::stringstream ss;
      ss << in.rdbuf();
      auto batches = semap::incremental::ParseUpdateStream(ss.str());
      if (!batches) {
        for (const auto& e : batches.errors()) {
          std::fprintf(stderr, "semap-dds-pub: %s\n", e.ToString().c_str());
        }
        return 1;
      }
      for (const auto& b : batches.value()) {
        pub.Publish(b);
        Pace(rate);
      }
    } else if (*office) {
      Office(pub, rate);
    } else if (*pose) {
      pub.PublishPose(args[0], {num(1), num(2), num(3)},
                      {num(4), num(5), num(6), num(7)});
    } else if (*addc) {
      semap::incremental::UpdateBatch b;
      b.Add(args[0], args[1], "map",
            semap::Transform(Eigen::Translation3d(num(2), num(3), num(4))));
      pub.Publish(b);
    } else if (*rmc) {
      semap::incremental::UpdateBatch b;
      b.Remove(args[0]);
      pub.Publish(b);
    }
    if (!pub.WaitForAcks(wait_ms)) {
      std::fprintf(stderr, "semap-dds-pub: not all samples acknowledged\n");
      return 1;
    }
  } catch (const semap::Error& e) {
    std::fprintf(stderr, "semap-dds-pub: %s\n", e.info().ToString().c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "semap-dds-pub: %s\n", e.what());
    return 1;
  }
  return 0;
}
