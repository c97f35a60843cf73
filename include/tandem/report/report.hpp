#pragma once
/// @file
/// The visual report of a plan: one self-contained `report.html` (inline SVG figures and inline
/// JavaScript, no network) built from the files a plan writes into its output folder:
/// - `trajectory.csv` and `summary.json` (required; the scene is read back from
///   summary.json's `parameters`);
/// - `clearance.csv` and `clearance.json` (optional; the clearance figure says "no data" without
///   them).
///
/// Figures (element ids): `fig-motion` (top view, four snapshots and the map slice, Pajak 2018
/// Figs. 4 and 8), `fig-joints` (joint trajectories with their limits, Figs. 5 and 9),
/// `fig-torques` (torques with their limits, Figs. 6, 7, 10 and 11), `fig-manipulability` (w per
/// robot and w_total, Figs. 18 and 19), `fig-clearance` (minimum distance per pair class, with
/// delta), `fig-playback` (animated top view with play/pause and a time slider); the summary
/// numbers are in `summary-table`. docs/report.md describes the figures.

#include <string>

namespace tandem {

/// The report of the plan in `out_dir` as an HTML document.
/// @throws Error naming the file when an input is missing or malformed (including an obstacle's
///         map or mesh file named by summary.json).
std::string report_html(const std::string& out_dir);

/// Writes `out_dir/report.html` (through a temporary file and a rename: whole or not at all).
/// @throws Error naming the file when an input is missing or malformed or the report cannot be
///         written.
void write_report(const std::string& out_dir);

}  // namespace tandem
