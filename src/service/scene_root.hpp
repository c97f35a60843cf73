#pragma once
// The scene root: the only folder the service reads files from. Names of scenes, and every file
// a scene refers to (meshes, OctoMaps; inline scenes included), are checked against it: no
// absolute paths, no `..`, and no symbolic link that resolves outside it.

#include <filesystem>
#include <string>
#include <vector>

#include <tandem/model/system_model.hpp>

namespace tandem::service {

class SceneRoot {
 public:
  /// @throws Error when `dir` is not an existing folder.
  explicit SceneRoot(const std::string& dir);

  /// The canonical path of the root.
  const std::filesystem::path& path() const { return root_; }

  /// The file of the scene `name` (a relative path under the root, `.yaml` optional).
  /// @throws RequestError 400 (malformed name), 403 (escapes the root), 404 (no such scene).
  std::filesystem::path scene_file(const std::string& name) const;

  /// Rejects (403) any `file:` value in the YAML text that is absolute or contains `..`, before
  /// the scene parser looks at the file system. The text is read as the scene parser reads it
  /// (io_detail::load_yaml_document): malformed YAML, or a document past the parser's size limits
  /// (docs/scene-format.md, "Limits"), throws the parser's tandem::Error.
  void check_file_keys(const std::string& yaml_text, const std::string& source_name) const;

  /// Rejects (403) a parsed scene whose mesh or OctoMap files resolve outside the root
  /// (symbolic links followed). The message names the key path.
  void check_scene_files(const SceneModel& scene) const;

  /// Scene names (relative paths without `.yaml`) of the YAML files under the root, sorted.
  std::vector<std::string> scene_names() const;

  /// True when `file`, with symbolic links resolved, lies under the root.
  bool contains(const std::filesystem::path& file) const;

 private:
  std::filesystem::path root_;
};

}  // namespace tandem::service
