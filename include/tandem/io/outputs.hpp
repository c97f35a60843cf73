#pragma once
/// @file
/// The output contract of a plan (other tools and tests rely on it):
/// - `trajectory.csv`: header row, then one row per sample: `t`; per robot i = 1, 2, ...:
///   `r{i}.x r{i}.y r{i}.theta r{i}.phi1 r{i}.phi2 r{i}.q1 .. r{i}.qK`, the same with `_dot` and
///   `_ddot`, torques `r{i}.u1 .. r{i}.u{2+K}` (wheels first), manipulability `r{i}.w`; then
///   `w_total` (eq. 55) and `obj.x obj.y obj.phi`. SI units, radians.
/// - `summary.json`: status, constraint measures, `provenance` (`source_file`, `tandem_version`)
///   and `parameters`: the scene as a complete `tandem-scene/1` document (docs/scene-format.md,
///   "The scene echo"), which parse_scene reads back to the same SceneModel.
/// Files are written to a temporary name and renamed: whole or not at all.

#include <string>
#include <vector>

#include <tandem/model/system_model.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {

/// Column names of trajectory.csv for the scene's robots.
std::vector<std::string> trajectory_columns(const SceneModel& scene);

/// @throws Error when the file cannot be written.
void write_trajectory_csv(const SceneModel& scene, const PlanResult& result, const std::string& file);

/// The summary as a JSON text (pretty-printed).
std::string summary_json(const SceneModel& scene, const PlanResult& result);
void write_summary_json(const SceneModel& scene, const PlanResult& result, const std::string& file);

/// Writes `text` to `file` through a temporary file in the same folder and a rename.
/// @throws Error naming the file when it cannot be written.
void write_file_atomically(const std::string& file, const std::string& text);

/// Reads a trajectory.csv (from tandem or another planner) back into samples: t, q and qd; qdd
/// (zero when its columns are absent); u, w, w_total and the object pose when all their columns
/// are there (else u and w stay empty, w_total and the pose zero).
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
