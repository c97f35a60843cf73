#pragma once
/// @file
/// `route.json` (format `tandem-route/1`, docs/cli.md): the route, its footprint, the planner's
/// statistics and the reference sampled at `rate_hz` (plus the final instant), as columns.

#include <string>

#include <tandem/route/footprint_field.hpp>
#include <tandem/route/route.hpp>

namespace tandem {

/// Samples of the reference per second in route.json.
inline constexpr double kRouteJsonRate_hz = 20.0;

/// The route as a JSON text (pretty-printed).
std::string route_json(const SceneModel& scene, const Footprint& footprint, const RouteResult& route,
                       double rate_hz = kRouteJsonRate_hz);

/// The route's part of a plan's summary.json (docs/cli.md): mode, status, message, goal, turn,
/// waypoints and the statistics, as one JSON object text.
std::string route_summary_json(const RouteResult& route);

/// Writes route_json(...) to `file` whole or not at all.
/// @throws Error when the file cannot be written.
void write_route_json(const SceneModel& scene, const Footprint& footprint, const RouteResult& route,
                      const std::string& file);

}  // namespace tandem
