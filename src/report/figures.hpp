#pragma once
// The report's figures, each a `<section>` with a fixed id (see tandem/report/report.hpp).

#include <string>

#include "report/report_data.hpp"

namespace tandem::report {

std::string summary_section(const ReportData& data);        ///< id summary-table
std::string motion_figure(const ReportData& data);          ///< id fig-motion
std::string joints_figure(const ReportData& data);          ///< id fig-joints
std::string torques_figure(const ReportData& data);         ///< id fig-torques
std::string manipulability_figure(const ReportData& data);  ///< id fig-manipulability
std::string clearance_figure(const ReportData& data);       ///< id fig-clearance
std::string playback_figure(const ReportData& data);        ///< id fig-playback

}  // namespace tandem::report
