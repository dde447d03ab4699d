// SPDX-License-Identifier: Apache-2.0
// The public entry points for scene files: LoadScene and LoadSceneString read
// the text (scene_document.cpp), decode it (scene_decode.cpp) and link it
// (scene_link.cpp); SceneDescription's lookups by name. Writing back is
// scene_write.cpp's job.
#include "core/scene/scene.h"

#include <filesystem>
#include <string>
#include <utility>

#include "core/scene/scene_internal.h"

namespace semap {

std::optional<size_t> SceneDescription::FindModel(
    const std::string& name) const {
  for (size_t i = 0; i < models.size(); ++i) {
    if (models[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<size_t> SceneDescription::FindInstance(
    const std::string& name) const {
  for (size_t i = 0; i < instances.size(); ++i) {
    if (instances[i].name == name) return i;
  }
  return std::nullopt;
}

namespace {

namespace fs = std::filesystem;

using internal::Context;
using internal::Decoded;
using internal::DecodeScene;
using internal::LinkScene;
using internal::LooksLikeJson;
using internal::ReadFileChecked;

SceneDescription Parse(const std::string& text, Context ctx) {
  ctx.json = LooksLikeJson(text, ctx.name);
  Decoded decoded = DecodeScene(text, ctx);
  LinkScene(ctx, decoded);
  decoded.scene.source = ctx.name;
  decoded.scene.base_dir = ctx.base_dir;
  return std::move(decoded.scene);
}

}  // namespace

SceneDescription LoadScene(const std::string& path,
                           const SceneOptions& options) {
  const std::string text = ReadFileChecked(path, options);
  std::string base = fs::path(path).parent_path().string();
  if (base.empty()) base = ".";
  return LoadSceneString(text, base, path, options);
}

SceneDescription LoadSceneString(const std::string& text,
                                 const std::string& base_dir,
                                 const std::string& name,
                                 const SceneOptions& options) {
  if (text.size() > options.max_file_bytes) {
    throw Error(ErrorCode::kTooLarge, name,
                "scene text has " + std::to_string(text.size()) +
                    " bytes, more than the limit of " +
                    std::to_string(options.max_file_bytes));
  }
  Context ctx;
  ctx.name = name;
  ctx.base_dir = base_dir;
  ctx.options = options;
  return Parse(text, std::move(ctx));
}

}  // namespace semap
