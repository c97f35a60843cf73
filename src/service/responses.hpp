#pragma once
// Response bodies of the service, as text: job status, trajectory JSON
// {"columns": [...], "rows": [[...], ...]} and error bodies.

#include <string>
#include <vector>

#include "service/plan_service.hpp"

namespace tandem::service {

/// `{"error": {"code": code, "message": message}}`
std::string error_body(const std::string& code, const std::string& message);

/// GET /v1/plans/{id}: state, progress, plan status when done, error when failed, links.
std::string status_json(const JobSnapshot& job);

/// `{"columns": [...], "rows": [[...], ...]}` (non-finite values as null), the rows of
/// tandem::trajectory_row() (`?format=csv` is tandem::trajectory_csv(), trajectory.csv).
std::string trajectory_json(const SceneModel& scene, const PlanResult& result);

}  // namespace tandem::service
