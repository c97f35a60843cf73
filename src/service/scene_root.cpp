#include "service/scene_root.hpp"

#include <algorithm>
#include <yaml-cpp/yaml.h>

#include "io/yaml_document.hpp"
#include "service/request_error.hpp"
#include <tandem/core/error.hpp>

namespace tandem::service {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxNameLength = 200;
constexpr std::size_t kMaxListedScenes = 1000;

bool is_name_character(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/';
}

RequestError outside_root(const std::string& what, const std::string& why) {
  return RequestError(403, "path_outside_scene_root",
                      what + ": " + why + " (files are read only under the scene root and the data roots, --data-root)");
}

bool under(const fs::path& root, const fs::path& resolved) {
  const auto [root_end, ignored] = std::mismatch(root.begin(), root.end(), resolved.begin(), resolved.end());
  return root_end == root.end();
}

/// `file` with symbolic links resolved (as far as it exists) and `..` removed; empty on error.
fs::path resolved(const fs::path& file) {
  std::error_code ec;
  fs::path path = fs::weakly_canonical(file, ec);
  return ec ? fs::path() : path;
}

/// The refusal of the written path `text` (key `where`) that resolves to `path`.
RequestError refused_file(const std::string& where, const std::string& text, const fs::path& path) {
  const bool absolute = fs::path(text).is_absolute();
  return outside_root(where, "'" + text + "'" + (absolute ? " (an absolute path)" : "") + " resolves to '" + path.string() +
                                 "', outside the allowed folders");
}

/// Walks the whole document, aliases expanded: load_yaml_document has bounded its node count
/// and depth, with aliases counted as expanded.
template <typename Check>
void check_file_keys_in(const YAML::Node& node, const std::string& path, const Check& check) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) check_file_keys_in(node[i], path + "[" + std::to_string(i) + "]", check);
  } else if (node.IsMap()) {
    for (const auto& entry : node) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
      const std::string child = path.empty() ? key : path + "." + key;
      if (key == "file" && entry.second.IsScalar()) check(child, entry.second.Scalar());
      check_file_keys_in(entry.second, child, check);
    }
  }
}

}  // namespace

SceneRoot::SceneRoot(const std::string& dir, const std::vector<std::string>& data_roots) {
  std::error_code ec;
  throw_unless(fs::is_directory(dir, ec), "--scene-root: expected an existing folder, got '" + dir + "'");
  root_ = fs::canonical(dir, ec);
  throw_unless(!ec, "--scene-root: cannot resolve '" + dir + "': " + ec.message());
  for (const std::string& data : data_roots) {
    throw_unless(fs::is_directory(data, ec), "--data-root: expected an existing folder, got '" + data + "'");
    data_roots_.push_back(fs::canonical(data, ec));
    throw_unless(!ec, "--data-root: cannot resolve '" + data + "': " + ec.message());
  }
}

bool SceneRoot::in_scene_root(const fs::path& file) const {
  const fs::path path = resolved(root_ / file);  // an absolute `file` replaces root_
  return !path.empty() && under(root_, path);
}

bool SceneRoot::in_allowed_roots(const fs::path& file) const {
  const fs::path path = resolved(root_ / file);
  if (path.empty()) return false;
  if (under(root_, path)) return true;
  return std::any_of(data_roots_.begin(), data_roots_.end(), [&](const fs::path& root) { return under(root, path); });
}

fs::path SceneRoot::scene_file(const std::string& name) const {
  const std::string where = "scene '" + name + "'";
  if (name.empty()) throw RequestError(400, "invalid_scene_name", "scene: expected a scene name, got an empty string");
  if (name.size() > kMaxNameLength || !std::all_of(name.begin(), name.end(), is_name_character)) {
    throw RequestError(400, "invalid_scene_name",
                       where + ": expected at most 200 letters, digits, '_', '-', '.' and '/'");
  }
  fs::path file(name);
  if (file.extension() != ".yaml" && file.extension() != ".yml") file += ".yaml";
  if (!in_scene_root(file)) throw outside_root(where, "resolves to a file outside the scene root");
  std::error_code ec;
  if (!fs::is_regular_file(root_ / file, ec)) {
    throw RequestError(404, "scene_not_found", where + ": no such scene under the scene root (see GET /v1/scenes)");
  }
  return fs::weakly_canonical(root_ / file);
}

void SceneRoot::check_file_keys(const std::string& yaml_text, const std::string& source_name, const fs::path& base_dir) const {
  // The scene parser's own reading: malformed YAML and documents past its size limits are
  // tandem::Errors here already, as they would be from parse_scene.
  const YAML::Node document = io_detail::load_yaml_document(yaml_text, source_name);
  const auto check = [&](const std::string& where, const std::string& text) {
    const fs::path written(text);
    const fs::path path = resolved(written.is_absolute() ? written : base_dir / written);
    if (path.empty() || !in_allowed_roots(path)) throw refused_file(source_name + ": " + where, text, path);
  };
  check_file_keys_in(document, "", check);
}

void SceneRoot::check_scene_files(const SceneModel& scene) const {
  const auto check = [&](const std::string& where, const std::string& file) {
    if (!file.empty() && !in_allowed_roots(file)) throw refused_file(scene.source_file + ": " + where, file, resolved(file));
  };
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotModel& robot = scene.robots[i];
    const std::string r = "robots[" + std::to_string(i) + "]";
    check(r + ".platform.geometry.mesh.file", robot.platform.geometry.mesh_file);
    for (std::size_t k = 0; k < robot.arm.links.size(); ++k)
      check(r + ".arm.links[" + std::to_string(k) + "].geometry.mesh.file", robot.arm.links[k].geometry.mesh_file);
  }
  check("object.geometry.mesh.file", scene.object.geometry.mesh_file);
  for (std::size_t j = 0; j < scene.obstacles.size(); ++j) {
    const ObstacleSpec& o = scene.obstacles[j];
    const std::string where = "obstacles[" + std::to_string(j) + "] (" + o.name + ")";
    check(where + ".mesh.file", o.geometry.mesh_file);
    check(where + ".octomap.file", o.octomap_file);
  }
}

std::vector<std::string> SceneRoot::scene_names() const {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(root_, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end && names.size() < kMaxListedScenes; it.increment(ec)) {
    const fs::path& file = it->path();
    if (file.extension() != ".yaml" && file.extension() != ".yml") continue;
    std::error_code type_error;
    if (!fs::is_regular_file(file, type_error) || !in_scene_root(file)) continue;
    fs::path name = file.lexically_relative(root_);
    if (name.extension() == ".yaml") name.replace_extension();
    names.push_back(name.generic_string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace tandem::service
