#pragma once
// What a worker process hands back to the service, through a file in the service's private
// spool folder: how the plan ended, and for a finished plan its PlanResult and ClearanceReport,
// bit for bit (doubles as their 8 bytes), so that the service answers exactly what an
// in-process plan would have given (and the CLI writes).

#include <optional>
#include <string>

#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem::service {

/// How a worker's plan ended, as the worker saw it.
struct WorkerReport {
  enum class End { kDone, kTimeLimit, kCancelled, kError };
  End end = End::kError;
  PlanResult result;                         ///< kDone
  std::optional<ClearanceReport> clearance;  ///< kDone, when the scene has a collision world
  std::string error_code, error_message;     ///< kError (`invalid_scene`, `internal_error`)
};

/// The report as bytes (little-endian, a magic and version first).
std::string encode_report(const WorkerReport& report);

/// The report of `bytes`. @throws std::runtime_error for truncated or malformed bytes.
WorkerReport decode_report(const std::string& bytes);

}  // namespace tandem::service
