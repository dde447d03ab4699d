// SPDX-License-Identifier: Apache-2.0
// semap-farm-gen: writes the harvest campaign of examples/agriculture as an
// update stream of GNSS fixes and joint positions (one batch per second,
// closed by "commit"). The combine harvester drives three tracks of field_1
// (north, south, north) with its auger folded; on the third track the
// tractor comes alongside on its left, the auger swings out over the
// trailer, the harvester overloads, the auger folds back and the tractor
// drives to the silo in the farmyard and stops beside it. The trailer
// follows the tractor through the hitch joint with a kinematic trailer
// model. Positions are computed in the map frame of farm.yaml and written
// as WGS84 latitude and longitude through core/common/geodetic.h
// (GeographicLib's LocalCartesian); the output is the same on every run.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/common/geodetic.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHarvesterSpeed = 5.0;  // m/s while harvesting
constexpr double kTractorSpeed = 8.0;    // m/s on its own
constexpr double kHitchToAxle = 4.0;     // m, hitch to the trailer's axle
constexpr double kAugerOut = 0.0;
constexpr double kAugerFolded = kPi / 2;
constexpr double kAugerStep = kPi / 8;  // rad per second while swinging
// The tractor's place beside the harvester, in the harvester's frame: the
// trailer rides 5.2 m to the left with the auger's pivot over its middle.
constexpr double kAlongsideLeft = 5.2;
constexpr double kAlongsideAhead = 5.6;
constexpr int kOverloadSeconds = 24;

struct Vec { double x = 0, y = 0; };

Vec operator+(Vec a, Vec b) { return {a.x + b.x, a.y + b.y}; }
Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y}; }
Vec operator*(double s, Vec a) { return {s * a.x, s * a.y}; }
double Length(Vec a) { return std::hypot(a.x, a.y); }

// A pose on the ground: position and yaw (radians from +x, counter-clockwise).
struct Pose2 {
  Vec p;
  double yaw = 0.0;
};

// Walks a polyline at a constant speed.
class PathWalker {
 public:
  PathWalker(std::vector<Vec> points, double speed)
      : points_(std::move(points)), speed_(speed) {}

  bool done() const { return next_ >= points_.size(); }

  // Advances one second (stops at the end) and returns the new pose.
  Pose2 Step() {
    double left = speed_;
    while (!done() && left > 0) {
      const Vec to = points_[next_] - pos_.p;
      const double d = Length(to);
      if (d > 1e-9) pos_.yaw = std::atan2(to.y, to.x);
      if (d <= left) {
        pos_.p = points_[next_++];
        left -= d;
      } else {
        pos_.p = pos_.p + (left / d) * to;
        left = 0;
      }
    }
    return pos_;
  }

  void Start(Pose2 at) {
    pos_ = at;
    next_ = 0;
  }

 private:
  std::vector<Vec> points_;
  double speed_;
  size_t next_ = 0;
  Pose2 pos_;
};

Vec Ahead(const Pose2& q, double ahead, double left) {
  const Vec f{std::cos(q.yaw), std::sin(q.yaw)};
  const Vec l{-f.y, f.x};
  return q.p + ahead * f + left * l;
}

double Wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

// The trailer's yaw after the tractor moved by `distance` (the standard
// one-trailer kinematics, integrated in small steps); returns the hitch
// angle (trailer yaw minus tractor yaw).
class TrailerModel {
 public:
  explicit TrailerModel(double yaw) : yaw_(yaw) {}

  double Follow(double tractor_yaw, double distance) {
    const int n = 20;
    for (int i = 0; i < n; ++i) {
      yaw_ += distance / n / kHitchToAxle * std::sin(tractor_yaw - yaw_);
    }
    return std::clamp(Wrap(yaw_ - tractor_yaw), -1.4, 1.4);
  }

 private:
  double yaw_;
};

class CampaignWriter {
 public:
  explicit CampaignWriter(const semap::GeodeticOrigin& origin)
      : origin_(origin) {}

  void Write(double t, const Pose2& harvester, const Pose2& tractor,
             double auger, double hitch) {
    Gnss(t, "harvester", harvester, false);
    Gnss(t, "tractor", tractor, false);
    Joint(t, "harvester", "auger_swivel", auger, false);
    Joint(t, "tractor", "hitch", hitch, true);
  }

 private:
  void Gnss(double t, const char* frame, const Pose2& q, bool commit) {
    const semap::GeodeticPoint g =
        semap::MapToGeodetic(origin_, semap::Vec3(q.p.x, q.p.y, 0.0));
    double heading = 90.0 - q.yaw * 180.0 / kPi;
    heading = std::fmod(heading + 360.0, 360.0);
    std::printf(
        "{\"t\": %g, \"gnss\": {\"frame\": \"%s\", \"lat\": %.10f, \"lon\": "
        "%.10f, \"alt\": %.4f, \"heading\": %.4f}%s}\n",
        t, frame, g.lat, g.lon, g.alt, heading, commit ? ", \"commit\": true" : "");
  }

  void Joint(double t, const char* instance, const char* joint, double q,
             bool commit) {
    std::printf(
        "{\"t\": %g, \"joints\": {\"instance\": \"%s\", \"positions\": "
        "{\"%s\": %.6f}}%s}\n",
        t, instance, joint, q, commit ? ", \"commit\": true" : "");
  }

  semap::GeodeticOrigin origin_;
};

// The campaign, second by second.
class Campaign {
 public:
  explicit Campaign(const semap::GeodeticOrigin& origin)
      : out_(origin),
        harvester_({{20, 295}, {28, 295}, {28, 5}, {36, 5}, {36, 295}},
                   kHarvesterSpeed),
        approach_({{-6.5, -8}, {31, -8}, {31, 12}}, kTractorSpeed),
        to_silo_({{31, 292}, {-6.5, 292}, {-6.5, 382}, {-52, 382}},
                 kTractorSpeed),
        trailer_(-kPi / 2) {
    h_ = {{20, 5}, kPi / 2};
    harvester_.Start(h_);
    tr_ = {{-6.5, 40}, -kPi / 2};
    approach_.Start(tr_);
  }

  void Run() {
    out_.Write(t_, h_, tr_, auger_, hitch_);
    // Track 1 and most of track 2 while the tractor waits on the road.
    while (!(h_.p.x >= 28 && h_.yaw < 0 && h_.p.y < 60)) Tick([] {});
    // It drives round the south headland to the foot of track 3 ...
    while (!approach_.done()) Tick([&] { Drive(approach_); });
    // ... and falls in beside the harvester when it comes up track 3.
    while (!(h_.p.x >= 36 && h_.yaw > 0 &&
             Ahead(h_, kAlongsideAhead, kAlongsideLeft).y >= tr_.p.y)) {
      Tick([] {});
    }
    while (auger_ > kAugerOut) Tick([&] { Alongside(); Swing(-kAugerStep); });
    for (int i = 0; i < kOverloadSeconds; ++i) Tick([&] { Alongside(); });
    while (auger_ < kAugerFolded) Tick([&] { Alongside(); Swing(kAugerStep); });
    // Full: to the silo, while the harvester finishes the track.
    to_silo_.Start(tr_);
    while (!to_silo_.done()) Tick([&] { Drive(to_silo_); });
    for (int i = 0; i < 3; ++i) Tick([] {});
  }

 private:
  template <class F>
  void Tick(F&& tractor_move) {
    t_ += 1;
    if (!harvester_.done()) h_ = harvester_.Step();
    tractor_move();
    out_.Write(t_, h_, tr_, auger_, hitch_);
  }

  void Drive(PathWalker& path) {
    const Vec before = tr_.p;
    tr_ = path.Step();
    hitch_ = trailer_.Follow(tr_.yaw, Length(tr_.p - before));
  }

  void Alongside() {
    const Vec before = tr_.p;
    tr_ = {Ahead(h_, kAlongsideAhead, kAlongsideLeft), h_.yaw};
    hitch_ = trailer_.Follow(tr_.yaw, Length(tr_.p - before));
  }

  void Swing(double step) {
    auger_ = std::clamp(auger_ + step, kAugerOut, kAugerFolded);
  }

  CampaignWriter out_;
  PathWalker harvester_;
  PathWalker approach_;
  PathWalker to_silo_;
  TrailerModel trailer_;
  Pose2 h_;
  Pose2 tr_;
  double auger_ = kAugerFolded;
  double hitch_ = 0.0;
  double t_ = 1.0;  // the k-th batch (seq k of semap replay) is at t = k
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"semap-farm-gen: the harvest campaign of examples/agriculture "
               "as a GNSS update stream on stdout"};
  semap::GeodeticOrigin origin{52.2833, 8.0500, 60.0};
  app.add_option("--lat", origin.lat, "latitude of farm.yaml's geodetic_origin")
      ->capture_default_str();
  app.add_option("--lon", origin.lon, "longitude of the origin")
      ->capture_default_str();
  app.add_option("--alt", origin.alt, "altitude of the origin (m)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  Campaign(origin).Run();
  return std::fflush(stdout) == 0 ? 0 : 1;
}
