#pragma once
/// @file
/// One table of names per enumeration of the model: what scene files, CLI options, the service,
/// summary.json and the report spell. Adding a value touches its enum and its table only.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <tandem/model/system_model.hpp>

namespace tandem {

/// One entry of a name table.
template <class Enum>
struct EnumName {
  Enum value;
  const char* name;
};

inline constexpr std::array<EnumName<Method>, 2> kMethodNames{
    {{Method::kLeaderFollower, "leader-follower"}, {Method::kCentralized, "centralized"}}};
inline constexpr std::array<EnumName<GainReading>, 2> kGainReadingNames{
    {{GainReading::kLiteral, "literal"}, {GainReading::kTimeScaling, "time-scaling"}}};
inline constexpr std::array<EnumName<GainMode>, 2> kGainModeNames{
    {{GainMode::kConstant, "constant"}, {GainMode::kAutoScale, "auto"}}};
inline constexpr std::array<EnumName<IntegratorMethod>, 2> kIntegratorMethodNames{
    {{IntegratorMethod::kDormandPrince54, "dopri5"}, {IntegratorMethod::kFehlberg78, "rkf78"}}};
inline constexpr std::array<EnumName<ManipulabilityMeasure>, 2> kManipulabilityNames{
    {{ManipulabilityMeasure::kFull, "full"}, {ManipulabilityMeasure::kArmOnly, "arm"}}};
inline constexpr std::array<EnumName<CollisionSettings::Shape>, 5> kPenaltyShapeNames{
    {{CollisionSettings::Shape::kQuadratic, "quadratic"},
     {CollisionSettings::Shape::kCubic, "cubic"},
     {CollisionSettings::Shape::kBarrier, "barrier"},
     {CollisionSettings::Shape::kCubicBarrier, "cubic-barrier"},
     {CollisionSettings::Shape::kCubicC3, "cubic-c3"}}};
inline constexpr std::array<EnumName<CollisionSettings::Tracking>, 2> kPenaltyTrackingNames{
    {{CollisionSettings::Tracking::kGaussNewton, "gauss-newton"}, {CollisionSettings::Tracking::kExact, "exact"}}};
inline constexpr std::array<EnumName<CollisionSettings::StaticDistance>, 3> kStaticDistanceNames{
    {{CollisionSettings::StaticDistance::kExact, "exact"},
     {CollisionSettings::StaticDistance::kField, "field"},
     {CollisionSettings::StaticDistance::kAuto, "auto"}}};
inline constexpr std::array<EnumName<CollisionSettings::MovingDistance>, 3> kMovingDistanceNames{
    {{CollisionSettings::MovingDistance::kExact, "exact"},
     {CollisionSettings::MovingDistance::kSpheres, "spheres"},
     {CollisionSettings::MovingDistance::kRefined, "refined"}}};
inline constexpr std::array<EnumName<TimingMode>, 2> kTimingModeNames{
    {{TimingMode::kPaper, "paper"}, {TimingMode::kOptimal, "optimal"}}};
inline constexpr std::array<EnumName<TorqueSplit>, 2> kTorqueSplitNames{
    {{TorqueSplit::kMinimumNorm, "minimum-norm"}, {TorqueSplit::kOptimized, "optimized"}}};
inline constexpr std::array<EnumName<RouteSettings::Mode>, 3> kRouteModeNames{
    {{RouteSettings::Mode::kStraight, "straight"},
     {RouteSettings::Mode::kAuto, "auto"},
     {RouteSettings::Mode::kWaypoints, "waypoints"}}};

/// The name of `value` in `table` ("?" for a value the table lacks, which a test rules out).
template <class Enum, std::size_t N>
constexpr const char* name_of(const std::array<EnumName<Enum>, N>& table, Enum value) {
  for (const auto& entry : table)
    if (entry.value == value) return entry.name;
  return "?";
}

/// The value named `name` in `table`, if any.
template <class Enum, std::size_t N>
constexpr std::optional<Enum> value_named(const std::array<EnumName<Enum>, N>& table, std::string_view name) {
  for (const auto& entry : table)
    if (name == entry.name) return entry.value;
  return std::nullopt;
}

/// Every name of `table`, in table order (e.g. for a CLI option's allowed values).
template <class Enum, std::size_t N>
std::vector<std::string> names_of(const std::array<EnumName<Enum>, N>& table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.emplace_back(entry.name);
  return names;
}

/// "a, b, c": the names of `table` for messages.
template <class Enum, std::size_t N>
std::string joined_names(const std::array<EnumName<Enum>, N>& table) {
  std::string text;
  for (const auto& entry : table) text += (text.empty() ? "" : ", ") + std::string(entry.name);
  return text;
}

inline const char* method_name(Method m) { return name_of(kMethodNames, m); }
inline const char* gain_reading_name(GainReading r) { return name_of(kGainReadingNames, r); }
inline const char* gain_mode_name(GainMode g) { return name_of(kGainModeNames, g); }
inline const char* integrator_method_name(IntegratorMethod m) { return name_of(kIntegratorMethodNames, m); }
inline const char* manipulability_name(ManipulabilityMeasure m) { return name_of(kManipulabilityNames, m); }
inline const char* penalty_shape_name(CollisionSettings::Shape s) { return name_of(kPenaltyShapeNames, s); }
inline const char* penalty_tracking_name(CollisionSettings::Tracking t) { return name_of(kPenaltyTrackingNames, t); }
inline const char* static_distance_name(CollisionSettings::StaticDistance d) { return name_of(kStaticDistanceNames, d); }
inline const char* moving_distance_name(CollisionSettings::MovingDistance d) { return name_of(kMovingDistanceNames, d); }
inline const char* timing_mode_name(TimingMode m) { return name_of(kTimingModeNames, m); }
inline const char* torque_split_name(TorqueSplit s) { return name_of(kTorqueSplitNames, s); }
inline const char* route_mode_name(RouteSettings::Mode m) { return name_of(kRouteModeNames, m); }

}  // namespace tandem
