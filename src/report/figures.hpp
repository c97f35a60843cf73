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
/// id fig-timing (timing_figure.cpp): s_dot(s) of the re-timing and the binding actuator along
/// the path; "" for a plan without one (timing: paper).
std::string timing_figure(const ReportData& data);
/// The summary table's "timing" entry of a re-timed plan (result.timing set).
std::string timing_summary(const PlanResult& result);


}  // namespace tandem::report
