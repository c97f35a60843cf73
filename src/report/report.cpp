#include <tandem/report/report.hpp>

#include <filesystem>
#include <sstream>

#include "report/figures.hpp"
#include "report/report_data.hpp"
#include "report/svg.hpp"
#include <tandem/io/outputs.hpp>
#include <tandem/model/names.hpp>

namespace tandem {
namespace {

constexpr const char* kStyle = R"CSS(
body { font-family: "DejaVu Sans", "Liberation Sans", Arial, Helvetica, sans-serif; margin: 16px 24px; color: #222; background: #fafafa; }
h1 { font-size: 22px; margin: 4px 0 2px; }
h2 { font-size: 17px; margin: 0 0 4px; }
.sub { color: #666; font-size: 13px; margin: 0 0 12px; }
section.figure { background: #fff; border: 1px solid #ddd; border-radius: 4px; padding: 10px 12px; margin: 0 0 14px; max-width: 1320px; }
.caption { font-size: 12.5px; color: #555; margin: 0 0 6px; }
.legend { font-size: 12.5px; margin: 0 0 4px; }
.swatch { display: inline-block; width: 14px; height: 10px; margin: 0 4px 0 10px; vertical-align: middle; }
.panels { display: flex; flex-wrap: wrap; gap: 8px; }
svg { display: block; }
.ptitle { font-size: 13px; font-weight: bold; }
table { border-collapse: collapse; font-size: 13px; }
table.summary th { text-align: left; font-weight: normal; color: #555; padding: 2px 16px 2px 0; }
table.summary td { font-family: "DejaVu Sans Mono", monospace; padding: 2px 0; }
table.pairs td, table.pairs th { border: 1px solid #ddd; padding: 2px 6px; font-size: 12px; }
tr.ok td { color: #1a7f37; font-weight: bold; }
tr.bad td { color: #c62828; font-weight: bold; }
.summary-grid { display: flex; gap: 32px; flex-wrap: wrap; }
.controls { margin: 4px 0 8px; font-size: 13px; }
.controls input[type=range] { width: 700px; vertical-align: middle; }
.nodata { color: #999; font-style: italic; }
ul.notes { font-size: 12px; color: #8a6d3b; }
)CSS";

}  // namespace

std::string report_html(const SceneModel& scene, const PlanResult& result, const ClearanceReport* clearance) {
  const report::ReportData data = report::build_report_data(scene, result, clearance);
  const std::string name = report::esc(scene.name);
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>tandem report: " << name
    << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  o << "<h1>tandem plan report: " << name << "</h1>\n<p class=\"sub\">" << method_name(scene.generator.method)
    << ", status " << status_name(result.status) << ", T = " << report::fmt(result.final_time_s) << " s"
    << (scene.source_file.empty() ? std::string() : "; scene " + report::esc(scene.source_file))
    << ". Trajectory generation for cooperating mobile manipulators (Pajak 2018).</p>\n";
  o << report::summary_section(data) << report::motion_figure(data) << report::joints_figure(data)
    << report::torques_figure(data) << report::timing_figure(data) << report::manipulability_figure(data)
    << report::clearance_figure(data)
    << report::playback_figure(data);
  o << "</body>\n</html>\n";
  return o.str();
}

void write_report(const std::string& out_dir) {
  const PlanFolder plan = read_plan_folder(out_dir);
  const std::string html = report_html(plan.scene, plan.result, plan.clearance ? &*plan.clearance : nullptr);
  write_file_atomically((std::filesystem::path(out_dir) / "report.html").string(), html);
}

}  // namespace tandem
