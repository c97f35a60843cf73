// The clearance report's warnings (a mesh that surrounds another body, issue 9 item 2) reach the
// user of `tandem report DIR`: clearance.json carries them, the folder reader reads them back,
// and report.html shows each, escaped, in its summary table.

#include <gtest/gtest.h>

#include <tandem/io/outputs.hpp>
#include <tandem/report/report.hpp>

#include "report/report_fixture.hpp"

namespace tandem {
namespace {

using namespace tandem::testing;

TEST(ClearanceWarnings, TravelThroughThePlanFolderIntoTheReport) {
  TempDir dir{"warnings"};
  const SceneModel scene = fixture_scene();
  const PlanResult result = fixture_result(scene);
  ClearanceReport clearance = fixture_clearance(scene, result);
  clearance.warnings = {"the mesh of r1/platform surrounds the centre of <crate>"};
  write_trajectory_csv(scene, result, dir.file("trajectory.csv"));
  write_summary_json(scene, result, dir.file("summary.json"));
  write_clearance(scene, clearance, dir.str());
  const PlanFolder back = read_plan_folder(dir.str());
  ASSERT_TRUE(back.clearance);
  EXPECT_EQ(back.clearance->warnings, clearance.warnings);
  const std::string html = report_html(back.scene, back.result, &*back.clearance);
  EXPECT_NE(html.find("<th>clearance warning</th><td>the mesh of r1/platform surrounds the centre of &lt;crate&gt;</td>"),
            std::string::npos);
}

TEST(ClearanceWarnings, AReportWithoutWarningsHasNoWarningRow) {
  const SceneModel scene = fixture_scene();
  const PlanResult result = fixture_result(scene);
  const ClearanceReport clearance = fixture_clearance(scene, result);
  ASSERT_TRUE(clearance.warnings.empty());
  EXPECT_EQ(report_html(scene, result, &clearance).find("clearance warning"), std::string::npos);
}

}  // namespace
}  // namespace tandem
