#pragma once
// The sizes the generators support, in one place: the stacked arrays of the index jets and the
// largest jet they are instantiated for. A scene beyond them is refused when it is loaded and
// again when a plan starts (a --method override may change the method), never in the middle
// of a plan.

#include <tandem/model/system_model.hpp>

namespace tandem::gen {

/// Coordinates of one generator block (one robot in leader-follower mode, all robots in
/// centralized mode): the size of the stacked jet array of accumulate_jet_fixed.
inline constexpr int kMaxBlockCoordinates = 64;
/// Variables of one index term (index_jet_dispatch.hpp instantiates jets up to this size).
inline constexpr int kMaxJetVariables = 24;

/// Checks the scene's robots against the limits of the method it asks for.
/// @throws Error naming the file, the method, the robots and their links, and the limit.
void check_generator_limits(const SceneModel& scene);

}  // namespace tandem::gen
