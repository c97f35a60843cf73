#pragma once
// Origins as scene files write them, `{xyz_m: [x, y, z], rpy_rad: [roll, pitch, yaw]}`: the
// rotation from fixed-axis angles (URDF: R = Rz(yaw) Ry(pitch) Rx(roll)) for the parser, and its
// inverse for the scene echo (scene_json.cpp), which must read back to the very same matrix.

#include <Eigen/Geometry>
#include <array>

namespace tandem::io_detail {

/// R = Rz(yaw) Ry(pitch) Rx(roll), evaluated as the scene parser always does (one expression, so
/// that the echo can reproduce its doubles exactly).
Eigen::Matrix3d rotation_from_rpy(const std::array<double, 3>& rpy_rad);

/// Angles (roll, pitch, yaw) with rotation_from_rpy(angles) == R bit for bit, values as scene
/// files write them preferred (decimals, m pi / n). Exact for every rotation the parser built
/// from such angles, including pitch = +-pi/2, and for most full-precision angles (92 % of random
/// ones in the principal ranges); otherwise the closest angles found, which rebuild R within
/// 4 ulp of 1 (tests/io/scene_roundtrip_test.cpp).
std::array<double, 3> rpy_from_rotation(const Eigen::Matrix3d& R);

}  // namespace tandem::io_detail
