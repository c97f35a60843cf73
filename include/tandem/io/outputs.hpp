#pragma once
/// @file
/// The output contract of a plan (other tools and tests rely on it):
/// - `trajectory.csv`: header row, then one row per sample: `t`; per robot i = 1, 2, ...:
///   `r{i}.x r{i}.y r{i}.theta r{i}.phi1 r{i}.phi2 r{i}.q1 .. r{i}.qK`, the same with `_dot` and
///   `_ddot`, torques `r{i}.u1 .. r{i}.u{2+K}` (wheels first), manipulability `r{i}.w`; then
///   `w_total` (eq. 55) and `obj.x obj.y obj.phi`. SI units, radians.
/// - `summary.json`: status, constraint measures and every parameter used.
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

/// Reads a trajectory.csv (from tandem or another planner) back into samples (t, q, qd; qdd and
/// u when present). @throws Error naming the file, row and column on malformed input.
std::vector<TrajectorySample> read_trajectory_csv(const SceneModel& scene, const std::string& file);

}  // namespace tandem
