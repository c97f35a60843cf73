#include "io/origin.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <vector>

namespace tandem::io_detail {
namespace {

using Angles = std::array<double, 3>;  // roll, pitch, yaw

long double entry(const Eigen::Matrix3d& R, int i, int j) { return static_cast<long double>(R(i, j)); }

/// Closed-form inverse of R = Rz(yaw) Ry(pitch) Rx(roll), in long double, each angle from its
/// own entries. At pitch = +-pi/2 exactly only yaw - roll (or yaw + roll) is defined: roll 0.
Angles closed_form_rpy(const Eigen::Matrix3d& R) {
  const long double cos_pitch = std::hypot(entry(R, 0, 0), entry(R, 1, 0));
  const double pitch = static_cast<double>(std::atan2(-entry(R, 2, 0), cos_pitch));
  if (cos_pitch == 0.0L) return {0.0, pitch, static_cast<double>(std::atan2(-entry(R, 0, 1), entry(R, 1, 1)))};
  return {static_cast<double>(std::atan2(entry(R, 2, 1), entry(R, 2, 2))), pitch,
          static_cast<double>(std::atan2(entry(R, 1, 0), entry(R, 0, 0)))};
}

/// Near pitch = +-pi/2 the entries that give roll and yaw one by one are small and carry little
/// of them, but yaw - roll (pitch > 0) or yaw + roll (pitch < 0) is well conditioned:
/// R12 - R01 = (1 + sin p) sin(y - r), R11 + R02 = (1 + sin p) cos(y - r),
/// -(R01 + R12) = (1 - sin p) sin(y + r), R11 - R02 = (1 - sin p) cos(y + r).
double gimbal_combination(const Eigen::Matrix3d& R, double pitch) {
  if (pitch > 0) return static_cast<double>(std::atan2(entry(R, 1, 2) - entry(R, 0, 1), entry(R, 1, 1) + entry(R, 0, 2)));
  return static_cast<double>(std::atan2(-(entry(R, 0, 1) + entry(R, 1, 2)), entry(R, 1, 1) - entry(R, 0, 2)));
}

/// Roll that completes `yaw` to the combination of gimbal_combination.
double roll_for(double yaw, double pitch, double combination) {
  return pitch > 0 ? yaw - combination : combination - yaw;
}

void add_unique(std::vector<double>& list, double v) {
  if (std::find(list.begin(), list.end(), v) == list.end()) list.push_back(v);
}

/// Values near `a` that a scene file is likely to have held, most likely first: zero, the
/// multiples m pi / n as the scene parser evaluates `m*pi/n`, `pi/n*m` and `-...`, decimals of
/// up to 9 significant digits; then `a` itself and its neighbours (whole ulps, then steps of
/// 2^-55 for angles below 1, where the entries of R carry less than a full ulp of the angle).
/// Angles a scene file is likely to hold (decimals of up to 9 significant digits, m pi / n as
/// the scene parser evaluates `m*pi/n` and `pi/n*m`) within 1e-9 of `a`, most likely first.
std::vector<double> written_values(double a) {
  std::vector<double> out;
  constexpr double kNear = 1e-9;
  if (std::abs(a) < kNear) add_unique(out, 0.0);
  const double pi = std::numbers::pi;
  if (std::abs(std::abs(a) - pi) < kNear) add_unique(out, -(a < 0 ? -pi : pi));  // -pi and pi: one angle
  for (int n : {1, 2, 3, 4, 5, 6, 8, 9, 10, 12, 16, 18, 20, 24, 36, 180}) {
    const long m = std::lround(std::abs(a) * n / pi);
    if (m == 0) continue;
    for (double v : {m * pi / n, pi / n * m})
      if (std::abs((a < 0 ? -v : v) - a) < kNear) add_unique(out, a < 0 ? -v : v);
  }
  for (int digits = 1; digits <= 9; ++digits) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*g", digits, a);
    const double v = std::strtod(text, nullptr);
    if (std::abs(v - a) < kNear * std::max(1.0, std::abs(a))) add_unique(out, v);
  }
  return out;
}

/// written_values(a), then `a` and its neighbours: whole ulps, and for angles below 1 steps of
/// 2^-55, where the entries of R resolve less than an ulp of the angle.
std::vector<double> candidates(double a) {
  std::vector<double> out = written_values(a);
  add_unique(out, a);
  double up = a, down = a;
  for (int k = 0; k < 4; ++k) {
    add_unique(out, up = std::nextafter(up, HUGE_VAL));
    add_unique(out, down = std::nextafter(down, -HUGE_VAL));
  }
  if (std::abs(a) < 1.0)
    for (int k = 1; k <= 8; ++k) {
      add_unique(out, a + std::ldexp(k, -55));
      add_unique(out, a - std::ldexp(k, -55));
    }
  return out;
}

double rebuild_error(const Angles& a, const Eigen::Matrix3d& R) { return (rotation_from_rpy(a) - R).cwiseAbs().maxCoeff(); }

/// The candidates around `guess`, in order of their rank summed over the three angles; updates
/// `best` (and `best_error`) with anything closer, stops at an exact rebuild.
void search(const Angles& guess, const Eigen::Matrix3d& R, Angles& best, double& best_error) {
  const std::array<std::vector<double>, 3> c = {candidates(guess[0]), candidates(guess[1]), candidates(guess[2])};
  const std::size_t last = c[0].size() + c[1].size() + c[2].size() - 3;
  for (std::size_t rank = 0; rank <= last && best_error > 0.0; ++rank)
    for (std::size_t i = 0; i < c[0].size() && i <= rank && best_error > 0.0; ++i)
      for (std::size_t j = 0; j < c[1].size() && i + j <= rank && best_error > 0.0; ++j) {
        const std::size_t k = rank - i - j;
        if (k >= c[2].size()) continue;
        const Angles a = {c[0][i], c[1][j], c[2][k]};
        const double error = rebuild_error(a, R);
        if (error < best_error) best = a, best_error = error;
      }
}

/// At pitch = +-pi/2: written splits of the combination (yaw m pi / n for n up to 24, or a
/// multiple of 0.05, from -pi to pi; roll then a written value). At pitch = +-pi/2 exactly several
/// splits may rebuild R: the first one is taken.
void search_written_splits(const Angles& guess, const Eigen::Matrix3d& R, Angles& best, double& best_error) {
  const double pitch = guess[1], combination = gimbal_combination(R, pitch);
  std::vector<double> yaws;
  for (int n : {2, 3, 4, 6, 8, 12, 24})
    for (int m = -n; m <= n; ++m) add_unique(yaws, m * std::numbers::pi / n);
  for (int m = -63; m <= 63; ++m) add_unique(yaws, std::strtod(std::to_string(m / 20.0).c_str(), nullptr));
  for (double yaw : yaws)
    for (double roll : written_values(std::remainder(roll_for(yaw, pitch, combination), 2.0 * std::numbers::pi)))
      for (double p : written_values(pitch)) {
        const double error = rebuild_error({roll, p, yaw}, R);
        if (error < best_error) best = {roll, p, yaw}, best_error = error;
        if (error == 0.0) return;
      }
}

}  // namespace

Eigen::Matrix3d rotation_from_rpy(const std::array<double, 3>& a) {
  return (Eigen::AngleAxisd(a[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::array<double, 3> rpy_from_rotation(const Eigen::Matrix3d& R) {
  // Many angle triples rebuild the same doubles; the closed form lands near the ones the scene
  // held. Take the first triple found that rebuilds R bit for bit (written values first), else
  // the closest.
  const Angles guess = closed_form_rpy(R);
  Angles best = guess;
  double best_error = std::numeric_limits<double>::infinity();
  // At pitch +-pi/2 (to the precision of R) the entries give roll and yaw one by one no more.
  const bool gimbal = std::abs(std::cos(guess[1])) < 1e-6;
  if (gimbal) search_written_splits(guess, R, best, best_error);
  search(guess, R, best, best_error);
  if (std::abs(std::sin(guess[1])) > 0.7) {  // near it: the split at the closed-form yaw
    const double combination = gimbal_combination(R, guess[1]);
    search({roll_for(guess[2], guess[1], combination), guess[1], guess[2]}, R, best, best_error);
  }
  return best;
}

}  // namespace tandem::io_detail
