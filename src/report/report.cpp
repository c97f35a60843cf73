#include <tandem/report/report.hpp>

#include <filesystem>
#include <sstream>

#include "report/figures.hpp"
#include "report/report_data.hpp"
#include "report/svg.hpp"
#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>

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

std::string report_html(const std::string& out_dir) {
  const report::ReportData data = report::load_report_data(out_dir);
  const nlohmann::json& s = data.summary;
  auto text = [&](const char* key) {
    return s.contains(key) && s.at(key).is_string() ? s.at(key).get<std::string>() : std::string();
  };
  const std::string scene = text("scene").empty() ? std::string("plan") : text("scene");
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>tandem report: "
    << report::esc(scene) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  o << "<h1>tandem plan report: " << report::esc(scene) << "</h1>\n<p class=\"sub\">"
    << report::esc(text("method")) << (text("method").empty() ? "" : ", ") << "status " << report::esc(text("status"))
    << ", T = " << report::fmt(s.at("final_time_s").get<double>()) << " s; folder "
    << report::esc(std::filesystem::absolute(out_dir).lexically_normal().string())
    << ". Trajectory generation for two cooperating mobile manipulators (Pajak 2018).</p>\n";
  o << report::summary_section(data) << report::motion_figure(data) << report::joints_figure(data)
    << report::torques_figure(data) << report::manipulability_figure(data) << report::clearance_figure(data)
    << report::playback_figure(data);
  o << "</body>\n</html>\n";
  return o.str();
}

void write_report(const std::string& out_dir) {
  const std::string html = report_html(out_dir);
  write_file_atomically((std::filesystem::path(out_dir) / "report.html").string(), html);
}

}  // namespace tandem
