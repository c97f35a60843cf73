#pragma once
/// @file
/// The output contract of a plan (other tools and tests rely on it):
/// - `trajectory.csv`: header row, then one row per sample: `t`; per robot i = 1, 2, ...:
///   `r{i}.x r{i}.y r{i}.theta r{i}.phi1 r{i}.phi2 r{i}.q1 .. r{i}.qK`, the same with `_dot` and
///   `_ddot`, torques `r{i}.u1 .. r{i}.u{2+K}` (wheels first), manipulability `r{i}.w`; then
///   `w_total` (eq. 55) and `obj.x obj.y obj.phi`; with a route (task.route.mode not straight)
///   the reference the object tracked, `ref.x ref.y ref.phi` (p_d). SI units, radians.
/// - `summary.json`: status, constraint measures, `provenance` (`source_file`, `tandem_version`)
///   and `parameters`: the scene as a complete `tandem-scene/1` document (docs/scene-format.md,
///   "The scene echo"), which parse_scene reads back to the same SceneModel.
/// A plan's files are written as one unit (OutputFolder): an interrupted run leaves the previous
/// outputs or the new ones, never a partial file or a mix of two runs.

#include <string>
#include <vector>

#include <tandem/model/system_model.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {

/// Whether trajectory.csv has the `ref.*` columns: a route mode other than straight (a plan that
/// found no route has no rows).
bool has_reference_columns(const SceneModel& scene);

/// Column names of trajectory.csv for the scene's robots.
std::vector<std::string> trajectory_columns(const SceneModel& scene);

/// One row of trajectory.csv: the sample's values in the order of trajectory_columns().
std::vector<double> trajectory_row(const SceneModel& scene, const TrajectorySample& sample);

/// The text of trajectory.csv (12 significant digits); the one writer of trajectory rows, shared
/// by write_trajectory_csv() and the service's trajectory responses.
std::string trajectory_csv(const SceneModel& scene, const PlanResult& result);

/// @throws Error when the file cannot be written.
void write_trajectory_csv(const SceneModel& scene, const PlanResult& result, const std::string& file);

/// The summary as a JSON text (pretty-printed).
std::string summary_json(const SceneModel& scene, const PlanResult& result);
void write_summary_json(const SceneModel& scene, const PlanResult& result, const std::string& file);

/// Writes `text` to `file` through a temporary file in the same folder, fsynced, and a rename
/// (the folder fsynced after it).
/// @throws Error naming the file when it cannot be written.
void write_file_atomically(const std::string& file, const std::string& text);

/// The files of one run written as one unit into the folder `dir`: each file goes into a
/// temporary sibling folder (`.<name>.tandem-staging-<pid>-<n>`) and is fsynced; commit() then
/// swaps that folder in for `dir` with one atomic rename (renameat2 RENAME_EXCHANGE), so that a
/// run interrupted at any point (SIGINT, SIGTERM, SIGKILL, power loss) leaves `dir` with either
/// its previous files or the new ones, never a partial file or files of two runs side by side.
/// Entries of an existing `dir` whose names are not in `owned_names` (files tandem does not
/// write, or does not write in this command) are carried over into the new folder (hard
/// links); owned names the run does not write again disappear. Staging folders left by killed
/// runs (their process gone) are removed when the next OutputFolder for `dir` is made.
class OutputFolder {
 public:
  /// Creates `dir`'s staging folder. `dir` must not be the working folder or contain it.
  /// @throws Error naming `dir` when it is not a folder or the staging folder cannot be made.
  OutputFolder(std::string dir, std::vector<std::string> owned_names);
  /// Removes the staging folder unless commit() succeeded.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// The staging folder holding the files added so far (e.g. for a report rendered from them).
  const std::string& staging_dir() const { return staging_; }
  /// Writes `staging_dir()/name` and fsyncs it. @throws Error naming `dir/name` on failure.
  void add(const std::string& name, const std::string& text);
  /// Swaps the staged files in for `dir`. @throws Error naming `dir` on failure (`dir` keeps
  /// its previous files).
  void commit();

 private:
  std::string dir_;      ///< as given (messages)
  std::string target_;   ///< absolute, symbolic link resolved
  std::string staging_;
  std::vector<std::string> owned_;
  bool committed_ = false;
};

/// The files `tandem plan` writes (the names an OutputFolder of a plan owns).
std::vector<std::string> plan_output_files();

/// Reads a trajectory.csv (from tandem or another planner) back into samples: t, q and qd; qdd
/// (zero when its columns are absent); u, w, w_total and the object pose when all their columns
/// are there (else u and w stay empty, w_total and the pose zero); the reference pose when the
/// three `ref.*` columns are there.
/// @throws Error naming the file, row and column on malformed input.
std::vector<TrajectorySample> read_trajectory_csv(const SceneModel& scene, const std::string& file);

/// A plan as summary.json describes it.
struct PlanSummary {
  SceneModel scene;          ///< parse_scene of `parameters`; source_file = provenance.source_file
  PlanResult result;         ///< every number of the summary; no samples
  std::string tandem_version;  ///< provenance.tandem_version
};

/// Reads a summary.json written by summary_json(). The scene echo goes through parse_scene (its
/// messages name `<file>: parameters`), so its mesh and map files must exist.
/// @throws Error naming the file and the key path when the file is missing or malformed.
PlanSummary read_summary_json(const std::string& file);

}  // namespace tandem
