#pragma once
// The scene root: the only folder the service reads scene files from, and the data roots, the
// further folders that mesh and map files may come from. Every path (scene names, and every file
// a scene refers to, inline scenes included) is decided on where it resolves, symbolic links
// followed: under an allowed root it is read, anywhere else it is refused (403) before the
// loader looks at it. `../meshes/x.stl` is fine when it resolves under a data root.

#include <filesystem>
#include <string>
#include <vector>

#include <tandem/model/system_model.hpp>

namespace tandem::service {

class SceneRoot {
 public:
  /// @throws Error when `dir` or one of `data_roots` is not an existing folder.
  explicit SceneRoot(const std::string& dir, const std::vector<std::string>& data_roots = {});

  /// The canonical path of the scene root.
  const std::filesystem::path& path() const { return root_; }

  /// The file of the scene `name` (a relative path under the root, `.yaml` optional).
  /// @throws RequestError 400 (malformed name), 403 (resolves outside the scene root), 404 (no such scene).
  std::filesystem::path scene_file(const std::string& name) const;

  /// Rejects (403) any `file:` value in the YAML text that resolves (against `base_dir`, links
  /// followed) outside the scene root and the data roots, before the scene parser looks at the
  /// file system. The text is read as the scene parser reads it (io_detail::load_yaml_document):
  /// malformed YAML, or a document past the parser's size limits (docs/scene-format.md,
  /// "Limits"), throws the parser's tandem::Error.
  void check_file_keys(const std::string& yaml_text, const std::string& source_name, const std::filesystem::path& base_dir) const;

  /// Rejects (403) a parsed scene whose mesh or OctoMap files resolve outside the allowed roots
  /// (symbolic links followed). The message names the key path.
  void check_scene_files(const SceneModel& scene) const;

  /// Scene names (relative paths without `.yaml`) of the YAML files under the root, sorted.
  std::vector<std::string> scene_names() const;

  /// True when `file` (relative to the scene root, or absolute), links resolved, lies under the scene root.
  bool in_scene_root(const std::filesystem::path& file) const;
  /// True when `file`, links resolved, lies under the scene root or a data root.
  bool in_allowed_roots(const std::filesystem::path& file) const;

 private:
  std::filesystem::path root_;
  std::vector<std::filesystem::path> data_roots_;
};

}  // namespace tandem::service
