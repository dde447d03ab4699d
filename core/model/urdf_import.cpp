// SPDX-License-Identifier: Apache-2.0
// URDF import: runs urdfdom with its console_bridge output captured (so the
// parser's reason reaches the Error instead of stderr), maps links, joints
// and collision (or visual) shapes into a Model, resolves and reads mesh
// files (package map, search path, pybullet-style fallbacks), and finalises
// the model. The only file that includes urdfdom.
#include "core/model/urdf_import.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <utility>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "core/common/error.h"

namespace semap {
namespace {

namespace fs = std::filesystem;

std::string Quote(const std::string& s) {
  return "\"" + s + "\"";
}

// Collects what urdfdom logs while it parses one document.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  // Not copyable or movable: installed by address.
  CapturingHandler() = default;
  CapturingHandler(const CapturingHandler&) = delete;
  CapturingHandler& operator=(const CapturingHandler&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level,
           const char* /*filename*/, int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      errors_.push_back(text);
    } else if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      warnings_.push_back(text);
    }
  }

  const std::vector<std::string>& errors() const { return errors_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  std::vector<std::string> errors_;
  std::vector<std::string> warnings_;
};

// console_bridge's handler and level are process-wide: one parse at a time.
std::mutex& ParseMutex() {
  static std::mutex mutex;
  return mutex;
}

// Installs a handler (and at least warning level) for its lifetime.
class ScopedConsoleCapture {
 public:
  ScopedConsoleCapture(const ScopedConsoleCapture&) = delete;
  ScopedConsoleCapture& operator=(const ScopedConsoleCapture&) = delete;

  explicit ScopedConsoleCapture(CapturingHandler* handler)
      : previous_level_(console_bridge::getLogLevel()) {
    console_bridge::useOutputHandler(handler);
    if (previous_level_ > console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
    }
  }
  ~ScopedConsoleCapture() {
    console_bridge::setLogLevel(previous_level_);
    console_bridge::restorePreviousOutputHandler();
  }

 private:
  console_bridge::LogLevel previous_level_;
};

std::string Join(const std::vector<std::string>& parts,
                 const std::string& separator) {
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i) out += separator;
    out += parts[i];
  }
  return out;
}

Transform ToTransform(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
  if (!(q.norm() > 0.0)) q = Eigen::Quaterniond::Identity();
  q.normalize();
  return MakeTransform(Vec3(pose.position.x, pose.position.y, pose.position.z),
                       q.toRotationMatrix());
}

Vec3 ToVec3(const urdf::Vector3& v) {
  return Vec3(v.x, v.y, v.z);
}

bool IsRegularFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// Result of resolving one mesh URI: the file found, or every path tried.
struct Resolution {
  std::optional<std::string> path;
  std::vector<std::string> tried;
};

Resolution ResolveMeshUri(const std::string& uri, const fs::path& base_dir,
                          const UrdfOptions& options,
                          const std::string& where) {
  Resolution result;
  auto try_path = [&](const fs::path& p) {
    if (result.path) return;
    result.tried.push_back(p.string());
    if (IsRegularFile(p)) result.path = p.string();
  };
  auto relative_to_base = [&](const fs::path& p) {
    return p.is_absolute() ? p : base_dir / p;
  };

  constexpr std::string_view kFile = "file://";
  constexpr std::string_view kPackage = "package://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest_all = uri.substr(kPackage.size());
    const size_t slash = rest_all.find('/');
    const std::string name = rest_all.substr(0, slash);
    const std::string rest =
        slash == std::string::npos ? std::string() : rest_all.substr(slash + 1);
    if (name.empty() || rest.empty()) {
      throw Error(
          ErrorCode::kBadValue, where,
          "mesh URI " + Quote(uri) + " is not of the form package://name/path");
    }
    if (auto it = options.packages.find(name); it != options.packages.end()) {
      try_path(fs::path(it->second) / rest);
    }
    for (const std::string& dir : options.package_search_path) {
      try_path(fs::path(dir) / name / rest);
    }
    // pybullet: strip package:// and resolve against the URDF's directory,
    // with and without the package name.
    try_path(base_dir / name / rest);
    try_path(base_dir / rest);
    // ROS layout: the URDF lives somewhere inside the package's directory.
    for (fs::path dir = base_dir; !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == name) {
        try_path(dir / rest);
        break;
      }
      if (dir == dir.parent_path()) break;
    }
    return result;
  }
  if (uri.rfind(kFile, 0) == 0) {
    try_path(relative_to_base(fs::path(uri.substr(kFile.size()))));
    return result;
  }
  if (const size_t scheme = uri.find("://"); scheme != std::string::npos) {
    throw Error(ErrorCode::kUnsupported, where,
                "mesh URI " + Quote(uri) + " has the unsupported scheme " +
                    Quote(uri.substr(0, scheme)) +
                    " (supported: plain paths, file://, package://)");
  }
  try_path(relative_to_base(fs::path(uri)));
  return result;
}

// Reads each mesh file once per import.
class MeshCache {
 public:
  const TriangleMesh& Read(const std::string& path, const MeshLimits& limits) {
    auto it = meshes_.find(path);
    if (it == meshes_.end()) {
      it = meshes_.emplace(path, ReadMeshFile(path, limits)).first;
    }
    return it->second;
  }

 private:
  std::map<std::string, TriangleMesh> meshes_;
};

class Importer {
 public:
  Importer(const UrdfOptions& options, fs::path base_dir, std::string source)
      : options_(options),
        base_dir_(std::move(base_dir)),
        source_(std::move(source)) {}

  Model Run(const std::string& xml) {
    urdf::ModelInterfaceSharedPtr parsed = Parse(xml);
    Model model;
    model.name = parsed->getName();
    model.source = source_;
    model.warnings = std::move(warnings_);
    if (model.name.empty()) {
      // humanoid.urdf has <robot name="">; a model needs a name.
      model.name = fs::path(source_).stem().string();
      if (model.name.empty()) model.name = "robot";
      model.warnings.push_back(source_ +
                               ": the robot has no name; it is named " +
                               Quote(model.name) + " after the file");
    }
    model.class_name = model.name;

    std::vector<urdf::LinkSharedPtr> links = OrderedLinks(*parsed);
    std::map<std::string, int> link_index;
    for (const urdf::LinkSharedPtr& link : links) {
      link_index.emplace(link->name, static_cast<int>(model.links.size()));
      model.links.push_back(Link{link->name, {}, nullptr, std::nullopt});
    }
    // Joints first: they are cheap to check, meshes are not.
    for (const auto& [name, joint] : parsed->joints_) {
      if (joint) model.joints.push_back(MapJoint(*joint, link_index));
    }
    // Joints in the order of their child links (root first, depth first).
    std::stable_sort(model.joints.begin(), model.joints.end(),
                     [](const Joint& a, const Joint& b) {
                       return a.child_link < b.child_link;
                     });
    for (size_t i = 0; i < links.size(); ++i) {
      model.links[i].shapes = MapShapes(*links[i], &model.warnings);
    }
    model.Finalize();
    return model;
  }

 private:
  std::string ElementLocation(const std::string& kind,
                              const std::string& name) const {
    return source_ + ", " + kind + " " + Quote(name);
  }

  urdf::ModelInterfaceSharedPtr Parse(const std::string& xml) {
    CapturingHandler handler;
    urdf::ModelInterfaceSharedPtr parsed;
    std::string exception_text;
    {
      std::lock_guard<std::mutex> lock(ParseMutex());
      ScopedConsoleCapture capture(&handler);
      try {
        parsed = urdf::parseURDF(xml);
      } catch (const std::exception& e) {
        exception_text = e.what();
      } catch (...) {
        exception_text = "unknown exception";
      }
    }
    if (!parsed) {
      std::vector<std::string> reasons = handler.errors();
      if (!exception_text.empty()) reasons.push_back(exception_text);
      if (reasons.empty()) reasons = handler.warnings();
      const std::string reason = reasons.empty()
                                     ? std::string("no reason given")
                                     : Join(reasons, "; ");
      throw Error(ErrorCode::kParse, source_,
                  "urdfdom could not parse the URDF: " + reason);
    }
    for (const std::string& text : handler.errors()) {
      warnings_.push_back("urdfdom: " + text);
    }
    for (const std::string& text : handler.warnings()) {
      warnings_.push_back("urdfdom: " + text);
    }
    return parsed;
  }

  // Root first, then depth first through child joints; links that the walk
  // does not reach (only possible in a broken tree) follow in name order, so
  // that Finalize() reports them.
  static std::vector<urdf::LinkSharedPtr> OrderedLinks(
      const urdf::ModelInterface& parsed) {
    std::vector<urdf::LinkSharedPtr> order;
    std::map<std::string, bool> placed;
    urdf::LinkSharedPtr root;
    if (auto it = parsed.links_.find(parsed.root_link_ ? parsed.root_link_->name
                                                       : std::string());
        it != parsed.links_.end()) {
      root = it->second;
    }
    if (root) {
      std::vector<urdf::LinkSharedPtr> stack{root};
      while (!stack.empty()) {
        urdf::LinkSharedPtr link = stack.back();
        stack.pop_back();
        if (!link || placed[link->name]) continue;
        placed[link->name] = true;
        order.push_back(link);
        for (auto it = link->child_links.rbegin();
             it != link->child_links.rend(); ++it) {
          stack.push_back(*it);
        }
      }
    }
    for (const auto& [name, link] : parsed.links_) {
      if (link && !placed[name]) {
        placed[name] = true;
        order.push_back(link);
      }
    }
    return order;
  }

  Joint MapJoint(const urdf::Joint& in,
                 const std::map<std::string, int>& link_index) const {
    const std::string where = ElementLocation("joint", in.name);
    Joint out;
    out.name = in.name;
    switch (in.type) {
      case urdf::Joint::FIXED:
        out.type = JointType::kFixed;
        break;
      case urdf::Joint::REVOLUTE:
        out.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        out.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        out.type = JointType::kPrismatic;
        break;
      case urdf::Joint::PLANAR:
      case urdf::Joint::FLOATING:
      default: {
        const char* type = in.type == urdf::Joint::PLANAR     ? "planar"
                           : in.type == urdf::Joint::FLOATING ? "floating"
                                                              : "unknown";
        throw Error(ErrorCode::kUnsupported, where,
                    std::string("joint type ") + type +
                        " is not supported (supported: fixed, revolute, "
                        "continuous, prismatic)");
      }
    }
    for (const auto& [role, name, index] :
         {std::tuple{"parent", &in.parent_link_name, &out.parent_link},
          std::tuple{"child", &in.child_link_name, &out.child_link}}) {
      auto it = link_index.find(*name);
      if (it == link_index.end()) {
        throw Error(
            ErrorCode::kUnknownLink, where,
            std::string(role) + " link " + Quote(*name) + " is not defined");
      }
      *index = it->second;
    }
    out.origin = ToTransform(in.parent_to_joint_origin_transform);
    if (out.type == JointType::kFixed) {
      out.axis = Vec3::UnitX();
    } else {
      out.axis = ToVec3(in.axis);
    }
    if (in.limits && (out.type == JointType::kRevolute ||
                      out.type == JointType::kPrismatic)) {
      out.has_limits = true;
      out.lower = in.limits->lower;
      out.upper = in.limits->upper;
    }
    return out;
  }

  template <class Element>
  std::optional<Shape> MapShape(const urdf::Link& link, const Element& element,
                                std::vector<std::string>* warnings) {
    const std::string where = ElementLocation("link", link.name);
    if (!element.geometry) {
      warnings->push_back(where +
                          ": a geometry element without a shape was "
                          "skipped");
      return std::nullopt;
    }
    Shape shape;
    shape.origin = ToTransform(element.origin);
    const urdf::Geometry& g = *element.geometry;
    switch (g.type) {
      case urdf::Geometry::BOX: {
        shape.kind = ShapeKind::kBox;
        shape.size = ToVec3(static_cast<const urdf::Box&>(g).dim);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        shape.kind = ShapeKind::kCylinder;
        shape.radius = c.radius;
        shape.length = c.length;
        break;
      }
      case urdf::Geometry::SPHERE: {
        shape.kind = ShapeKind::kSphere;
        shape.radius = static_cast<const urdf::Sphere&>(g).radius;
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        shape.kind = ShapeKind::kMesh;
        shape.file = m.filename;
        shape.scale = ToVec3(m.scale);
        if (!LoadMesh(&shape, where, warnings)) return std::nullopt;
        break;
      }
      default:
        warnings->push_back(where + ": a geometry of unknown type was skipped");
        return std::nullopt;
    }
    return shape;
  }

  // Resolves and reads the mesh; false when it was dropped with a warning.
  bool LoadMesh(Shape* shape, const std::string& where,
                std::vector<std::string>* warnings) {
    if (shape->file.empty()) {
      throw Error(ErrorCode::kMissingField, where, "mesh has no filename");
    }
    const Resolution found =
        ResolveMeshUri(shape->file, base_dir_, options_, where);
    if (!found.path) {
      throw Error(ErrorCode::kFileNotFound, where,
                  "mesh file " + Quote(shape->file) + " not found (tried " +
                      Join(found.tried, ", ") + ")");
    }
    shape->resolved_file = *found.path;
    try {
      shape->mesh = meshes_.Read(*found.path, options_.mesh_limits);
    } catch (const Error& e) {
      if (e.code() == ErrorCode::kUnsupported &&
          options_.skip_unsupported_meshes) {
        warnings->push_back(where + ": mesh " + Quote(shape->file) +
                            " was dropped: " + e.info().message);
        return false;
      }
      // The reader's location is the file, already named here.
      const std::string reason = e.info().location == *found.path
                                     ? e.info().message
                                     : std::string(e.what());
      throw Error(
          e.code(), where,
          "mesh " + Quote(shape->file) + " (" + *found.path + "): " + reason);
    }
    return true;
  }

  std::vector<Shape> MapShapes(const urdf::Link& link,
                               std::vector<std::string>* warnings) {
    std::vector<Shape> shapes;
    auto add = [&](const auto& elements) {
      for (const auto& element : elements) {
        if (!element) continue;
        if (auto shape = MapShape(link, *element, warnings)) {
          shapes.push_back(std::move(*shape));
        }
      }
    };
    if (!link.collision_array.empty()) {
      add(link.collision_array);
    } else if (link.collision) {
      add(std::vector<urdf::CollisionSharedPtr>{link.collision});
    } else if (options_.visual_fallback) {
      if (!link.visual_array.empty()) {
        add(link.visual_array);
      } else if (link.visual) {
        add(std::vector<urdf::VisualSharedPtr>{link.visual});
      }
    }
    return shapes;
  }

  const UrdfOptions& options_;
  fs::path base_dir_;
  std::string source_;
  std::vector<std::string> warnings_;
  MeshCache meshes_;
};

}  // namespace

Model ImportUrdf(const std::string& path, const UrdfOptions& options) {
  std::error_code ec;
  const fs::path file(path);
  if (!fs::exists(file, ec)) {
    throw Error(ErrorCode::kFileNotFound, path,
                "URDF file " + Quote(path) + " does not exist");
  }
  if (!fs::is_regular_file(file, ec)) {
    throw Error(ErrorCode::kFileNotFound, path,
                "URDF path " + Quote(path) + " is not a regular file");
  }
  const uintmax_t size = fs::file_size(file, ec);
  if (ec) {
    throw Error(ErrorCode::kFileNotFound, path,
                "cannot read the size of URDF file " + Quote(path) + ": " +
                    ec.message());
  }
  if (size > options.max_file_bytes) {
    throw Error(ErrorCode::kTooLarge, path,
                "URDF file " + Quote(path) + " has " + std::to_string(size) +
                    " bytes, more than the limit of " +
                    std::to_string(options.max_file_bytes));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw Error(ErrorCode::kFileNotFound, path,
                "cannot open URDF file " + Quote(path));
  }
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) {
    throw Error(ErrorCode::kFileNotFound, path,
                "error while reading URDF file " + Quote(path));
  }
  fs::path base_dir = file.parent_path();
  if (base_dir.empty()) base_dir = ".";
  return ImportUrdfString(contents.str(), base_dir.string(), path, options);
}

Model ImportUrdfString(const std::string& xml, const std::string& base_dir,
                       const std::string& source_name,
                       const UrdfOptions& options) {
  const std::string source =
      source_name.empty() ? std::string("<urdf string>") : source_name;
  if (xml.size() > options.max_file_bytes) {
    throw Error(ErrorCode::kTooLarge, source,
                "URDF document has " + std::to_string(xml.size()) +
                    " bytes, more than the limit of " +
                    std::to_string(options.max_file_bytes));
  }
  Importer importer(options, fs::path(base_dir.empty() ? "." : base_dir),
                    source);
  return importer.Run(xml);
}

}  // namespace semap
