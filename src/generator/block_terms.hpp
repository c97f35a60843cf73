#pragma once
// Pieces shared by the two generators: one robot's Taylor data placed into a block, and the
// error measure rows built from them.

#include <vector>

#include "generator/collision_penalty.hpp"
#include "generator/error_measure.hpp"
#include "generator/index_terms.hpp"
#include "generator/robot_taylor.hpp"
#include "generator/transversality.hpp"

namespace tandem::gen {

/// Views of robot i's coordinates inside a stacked vector.
inline Eigen::VectorXd segment_of(const Eigen::VectorXd& v, int offset, int size) {
  return v.segment(offset, size);
}

/// Fills E^II = A qd, its qd-Jacobian A and Adot qd for a robot placed at (row, col) of the block.
void place_nonholonomic_rows(const RobotTaylor& rt, const Eigen::VectorXd& qd_robot, int row, int col,
                             ErrorMeasure& e);

}  // namespace tandem::gen
