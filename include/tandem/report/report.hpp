#pragma once
/// @file
/// The visual report of a plan: one self-contained `report.html` (inline SVG figures and inline
/// JavaScript, no network), drawn from the model: the scene, the plan's result and, when the
/// scene has collision geometry, the clearance report. `tandem plan --report` renders it from
/// memory; `tandem report DIR` reads a plan folder back first (read_plan_folder).
///
/// Figures (element ids): `fig-motion` (top view, four snapshots and the map slice, Pajak 2018
/// Figs. 4 and 8), `fig-joints` (joint trajectories with their limits, Figs. 5 and 9),
/// `fig-torques` (torques with their limits, Figs. 6, 7, 10 and 11), `fig-manipulability` (w per
/// robot and w_total, Figs. 18 and 19), `fig-clearance` (minimum distance per pair class, with
/// delta), `fig-playback` (animated top view with play/pause and a time slider), and for a plan
/// re-timed with `timing: optimal` `fig-timing` (s_dot(s) and the binding actuator along the
/// path); the summary numbers are in `summary-table`. docs/report.md describes the figures.

#include <optional>
#include <string>

#include <tandem/model/system_model.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {

/// The report of a plan as an HTML document. `clearance` may be null (no clearance figure).
/// Mesh and map files of the scene are read for the outlines and the map slice.
/// @throws Error when the result has no samples, a sample does not fit the scene, or a mesh or
///         map file cannot be read.
std::string report_html(const SceneModel& scene, const PlanResult& result, const ClearanceReport* clearance = nullptr);

/// A plan read back from the folder `tandem plan --out DIR` wrote.
struct PlanFolder {
  SceneModel scene;                         ///< summary.json's scene echo (parse_scene)
  PlanResult result;                        ///< summary.json's numbers and trajectory.csv's samples
  std::optional<ClearanceReport> clearance; ///< clearance.json and clearance.csv, when both are there
};

/// Reads `dir`/summary.json, `dir`/trajectory.csv and, when present, `dir`/clearance.json and
/// `dir`/clearance.csv, `dir`/timing.json (into result.timing) and `dir`/route.json (into
/// result.route: status, waypoints, footprint). @throws Error naming the
/// file (and the key path, row or column) when one is missing or malformed.
PlanFolder read_plan_folder(const std::string& dir);

/// Writes `out_dir/report.html` for the plan in `out_dir` (read_plan_folder, then report_html;
/// through a temporary file and a rename: whole or not at all).
/// @throws Error naming the file when an input is missing or malformed or the report cannot be
///         written.
void write_report(const std::string& out_dir);

}  // namespace tandem
