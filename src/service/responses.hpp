#pragma once
// Response bodies of the service, as text: job status, trajectory (CSV exactly as
// trajectory.csv, or JSON {"columns": [...], "rows": [[...], ...]}) and error bodies.

#include <string>
#include <vector>

#include "service/plan_service.hpp"

namespace tandem::service {

/// `{"error": {"code": code, "message": message}}`
std::string error_body(const std::string& code, const std::string& message);

/// GET /v1/plans/{id}: state, progress, plan status when done, error when failed, links.
std::string status_json(const JobSnapshot& job);

/// One row of trajectory.csv per sample, in the order of trajectory_columns().
std::vector<double> trajectory_row(const SceneModel& scene, const TrajectorySample& sample);

/// Byte for byte what write_trajectory_csv() writes.
std::string trajectory_csv(const SceneModel& scene, const PlanResult& result);

/// `{"columns": [...], "rows": [[...], ...]}` (non-finite values as null).
std::string trajectory_json(const SceneModel& scene, const PlanResult& result);

}  // namespace tandem::service
