// linearize: the closed-loop ODE of a plan, linearised along its stored trajectory.
//
//   build/tools/diagnose/linearize SCENE TRAJECTORY.csv [T0 T1] [--penalties off]
//
// For every sample with T0 <= t <= T1 it builds the Jacobian of x' = (qd, g(t, q, qd)) by central
// differences of the generator's right-hand side g and prints the eigenvalue with the largest
// real part (a positive one is a mode that grows at that rate, 1/s) and the four coordinates that
// dominate its eigenvector. `--penalties off` evaluates g without the collision penalties at the
// same states, to tell the penalties' share from the generator's own (docs/robustness.md).
// Point-to-point plans only: a route's reference is not rebuilt.

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "generator/generator.hpp"
#include <tandem/io/outputs.hpp>
#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>

namespace {

struct Options {
  std::string scene, trajectory;
  double from = 0.0, to = 1e300;
  bool penalties = true;
};

Options parse(int argc, char** argv) {
  Options o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--penalties" && i + 1 < argc) o.penalties = std::string(argv[++i]) != "off";
    else positional.push_back(a);
  }
  if (positional.size() != 2 && positional.size() != 4)
    throw std::runtime_error("usage: linearize SCENE TRAJECTORY.csv [T0 T1] [--penalties off]");
  o.scene = positional[0];
  o.trajectory = positional[1];
  if (positional.size() == 4) {
    o.from = std::stod(positional[2]);
    o.to = std::stod(positional[3]);
  }
  return o;
}

/// Central-difference Jacobian of x' = (qd, g(t, q, qd)) at one state.
Eigen::MatrixXd closed_loop_jacobian(tandem::gen::Generator& g, double t, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& qd) {
  const int n = static_cast<int>(q.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  Eigen::VectorXd plus(n), minus(n);
  for (int k = 0; k < 2 * n; ++k) {
    Eigen::VectorXd qp = q, qm = q, vp = qd, vm = qd;
    Eigen::VectorXd& xp = k < n ? qp : vp;
    Eigen::VectorXd& xm = k < n ? qm : vm;
    const int c = k % n;
    const double h = 1e-6 * std::max(1.0, std::abs(xp[c]));
    xp[c] += h;
    xm[c] -= h;
    g.acceleration(t, qp, vp, plus);
    g.acceleration(t, qm, vm, minus);
    A.block(n, k, n, 1) = (plus - minus) / (2 * h);
  }
  return A;
}

void print_fastest_mode(double t, const Eigen::MatrixXd& A, const std::vector<std::string>& names) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  const Eigen::VectorXcd ev = es.eigenvalues();
  int best = 0;
  for (int k = 1; k < ev.size(); ++k)
    if (ev[k].real() > ev[best].real()) best = k;
  const Eigen::VectorXcd mode = es.eigenvectors().col(best);
  const int n = static_cast<int>(A.rows()) / 2;
  std::vector<std::pair<double, int>> weight;
  for (int k = 0; k < n; ++k) weight.emplace_back(std::abs(mode[k]), k);
  std::sort(weight.rbegin(), weight.rend());
  std::printf("%.4f,%.6g,%.6g", t, ev[best].real(), ev[best].imag());
  for (int k = 0; k < std::min(4, n); ++k) std::printf(",%s", names[weight[k].second].c_str());
  std::printf("\n");
}

/// The q columns of trajectory.csv (r<i>.x ... r<i>.q<K>), in the generator's coordinate order.
std::vector<std::string> coordinate_names(const tandem::SceneModel& scene, int n) {
  std::vector<std::string> names;
  for (const std::string& c : tandem::trajectory_columns(scene)) {
    const auto dot = c.find('.');
    if (dot == std::string::npos || c.ends_with("_dot") || c.ends_with("_ddot")) continue;
    const std::string owner = c.substr(0, dot), field = c.substr(dot + 1);
    const bool robot = owner.size() > 1 && owner[0] == 'r' &&
                       std::all_of(owner.begin() + 1, owner.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
    if (!robot || field[0] == 'u' || field == "w") continue;  // the robots' coordinates only
    names.push_back(c);
  }
  if (static_cast<int>(names.size()) != n) throw std::runtime_error("trajectory columns do not match the scene");
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    const tandem::SceneModel scene = tandem::load_scene(o.scene);
    if (scene.task.route.mode != tandem::RouteSettings::Mode::kStraight)
      throw std::runtime_error(o.scene + ": task.route.mode is not straight; linearize does not rebuild a route's "
                               "reference, so it linearises point-to-point plans only");
    const auto samples = tandem::read_trajectory_csv(scene, o.trajectory);
    auto world = o.penalties && scene.collision.enabled ? tandem::make_planning_world(scene) : nullptr;
    auto generator = tandem::gen::make_generator(scene, world.get());
    const std::vector<std::string> names = coordinate_names(scene, generator->coordinate_count());
    std::printf("t,max_real_per_s,imag_per_s,mode_1,mode_2,mode_3,mode_4\n");
    for (const auto& s : samples) {
      if (s.t < o.from || s.t > o.to) continue;
      try {
        print_fastest_mode(s.t, closed_loop_jacobian(*generator, s.t, s.q, s.qd), names);
      } catch (const std::exception& e) {
        std::printf("%.4f,,,%s\n", s.t, e.what());
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "linearize: %s\n", e.what());
    return 2;
  }
}
