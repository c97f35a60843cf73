#include <tandem/io/outputs.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "io/scene_json.hpp"
#include <tandem/core/error.hpp>
#include <tandem/model/names.hpp>
#include <tandem/route/route.hpp>
#include <tandem/route/route_json.hpp>
#include <tandem/version.hpp>
#include "io/json_write.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;

const char* kCoordinateNames[] = {"x", "y", "theta", "phi1", "phi2"};

/// `<pid>-<n>`: unique among the temporary names of this process and of every live process.
std::string unique_suffix() {
  static std::atomic<unsigned long> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

std::string errno_text(int error) { return std::strerror(error); }

/// Writes all of `text` to the new file `path` and fsyncs it; `shown` names it in messages.
void write_and_sync(const fs::path& path, const std::string& text, const std::string& shown) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  throw_unless(fd >= 0, shown + ": cannot open for writing: " + errno_text(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = errno;
      ::close(fd);
      throw Error(shown + ": write failed: " + errno_text(error));
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const int error = errno;
  const bool closed = ::close(fd) == 0;
  throw_unless(synced && closed, shown + ": write failed: " + errno_text(synced ? errno : error));
}

/// fsyncs a folder, so that the renames in it reach the disk.
void sync_folder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // nothing to sync through (the renames are done either way)
  ::fsync(fd);
  ::close(fd);
}

std::vector<std::string> coordinate_names(const RobotModel& robot, int index) {
  std::vector<std::string> names;
  const std::string p = "r" + std::to_string(index + 1) + ".";
  for (const char* c : kCoordinateNames) names.push_back(p + c);
  for (int k = 0; k < robot.joint_count(); ++k) names.push_back(p + "q" + std::to_string(k + 1));
  return names;
}


nlohmann::ordered_json per_robot(const SceneModel& scene, const std::vector<Eigen::VectorXd>& values) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (size_t i = 0; i < values.size(); ++i) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (int k = 0; k < values[i].size(); ++k) list.push_back(io_detail::finite_or_null<nlohmann::ordered_json>(values[i][k]));
    out[scene.robots[i].name] = list;
  }
  return out;
}

}  // namespace

bool has_reference_columns(const SceneModel& scene) { return scene.task.route.mode != RouteSettings::Mode::kStraight; }

std::vector<std::string> trajectory_columns(const SceneModel& scene) {
  std::vector<std::string> cols = {"t"};
  for (int i = 0; i < scene.robot_count(); ++i) {
    const RobotModel& robot = scene.robots[i];
    const auto names = coordinate_names(robot, i);
    for (const char* suffix : {"", "_dot", "_ddot"})
      for (const auto& n : names) cols.push_back(n + suffix);
    for (int k = 0; k < robot.control_count(); ++k) cols.push_back("r" + std::to_string(i + 1) + ".u" + std::to_string(k + 1));
    cols.push_back("r" + std::to_string(i + 1) + ".w");
  }
  for (const char* c : {"w_total", "obj.x", "obj.y", "obj.phi"}) cols.push_back(c);
  if (has_reference_columns(scene))
    for (const char* c : {"ref.x", "ref.y", "ref.phi"}) cols.push_back(c);
  return cols;
}

std::vector<double> trajectory_row(const SceneModel& scene, const TrajectorySample& s) {
  std::vector<double> row = {s.t};
  int offset = 0, offset_u = 0;
  for (int i = 0; i < scene.robot_count(); ++i) {
    const RobotModel& robot = scene.robots[i];
    const int n = robot.coordinate_count(), nu = robot.control_count();
    for (const Eigen::VectorXd* v : {&s.q, &s.qd, &s.qdd})
      for (int k = 0; k < n; ++k) row.push_back((*v)[offset + k]);
    for (int k = 0; k < nu; ++k) row.push_back(s.u[offset_u + k]);
    row.push_back(s.w[i]);
    offset += n;
    offset_u += nu;
  }
  for (double v : {s.w_total, s.object_pose[0], s.object_pose[1], s.object_pose[2]}) row.push_back(v);
  if (has_reference_columns(scene))
    for (int k = 0; k < 3; ++k) row.push_back(s.reference_pose[k]);
  return row;
}

std::string trajectory_csv(const SceneModel& scene, const PlanResult& result) {
  std::ostringstream out;
  out << std::setprecision(12);
  const std::vector<std::string> columns = trajectory_columns(scene);
  for (size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << '\n';
  for (const TrajectorySample& s : result.samples) {
    const std::vector<double> row = trajectory_row(scene, s);
    for (size_t c = 0; c < row.size(); ++c) {
      if (c) out << ',';
      out << row[c];
    }
    out << '\n';
  }
  return out.str();
}

void write_file_atomically(const std::string& file, const std::string& text) {
  const fs::path target(file);
  const fs::path temp = target.parent_path() / ("." + target.filename().string() + ".tmp-" + unique_suffix());
  try {
    write_and_sync(temp, text, file);
  } catch (const Error&) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw;
  }
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw Error(file + ": cannot rename the temporary file: " + ec.message());
  }
  sync_folder(target.parent_path().empty() ? fs::path(".") : target.parent_path());
}

void write_trajectory_csv(const SceneModel& scene, const PlanResult& result, const std::string& file) {
  write_file_atomically(file, trajectory_csv(scene, result));
}

std::string summary_json(const SceneModel& scene, const PlanResult& r) {
  nlohmann::ordered_json j;
  j["method"] = method_name(scene.generator.method);
  j["scene"] = scene.name;
  j["status"] = status_name(r.status);
  j["message"] = r.message;
  j["converged"] = r.converged;
  j["limits_satisfied"] = r.limits_satisfied;
  j["clearance_ok"] = r.clearance_ok ? nlohmann::json(*r.clearance_ok) : nlohmann::json(nullptr);
  j["final_time_s"] = r.final_time_s;
  j["lambda_L"] = r.lambda_L;
  j["max_abs_torque"] = per_robot(scene, r.metrics.max_abs_torque);
  j["torque_ratio"] = per_robot(scene, r.metrics.torque_ratio);
  j["max_torque_ratio"] = r.metrics.max_torque_ratio;
  j["closed_chain_residual_max_m"] = r.metrics.closed_chain_residual_max_m;
  j["closed_chain_orientation_residual_max_rad"] = r.metrics.closed_chain_orientation_residual_max_rad;
  j["initial_closed_chain_residual_m"] = r.metrics.initial_closed_chain_residual_m;
  j["nonholonomic_residual_max"] = r.metrics.nonholonomic_residual_max;
  j["joint_limit_use_max"] = r.metrics.joint_limit_use_max;
  j["cond_E_max"] = r.metrics.cond_E_max;
  j["cond_JR_max"] = r.metrics.cond_JR_max;
  j["hessian_floor_lift_max"] = r.metrics.hessian_floor_lift_max;
  j["min_distance_m"] = io_detail::finite_or_null<nlohmann::ordered_json>(r.metrics.min_distance_m);
  j["steps"] = r.steps;
  j["rhs_evaluations"] = r.rhs_evaluations;
  j["compute_time_s"] = r.compute_time_s;
  j["samples"] = r.samples.size();
  nlohmann::ordered_json search = nlohmann::ordered_json::array();
  for (const auto& [lambda, ratio] : r.gain_search)
    search.push_back({{"lambda_L", lambda}, {"max_torque_ratio", io_detail::finite_or_null<nlohmann::ordered_json>(ratio)}});
  j["gain_search"] = search;
  j["route"] = r.route ? nlohmann::ordered_json::parse(route_summary_json(*r.route))
                       : nlohmann::ordered_json{{"mode", route_mode_name(scene.task.route.mode)}};
  j["provenance"] = {{"source_file", scene.source_file}, {"tandem_version", kVersion}};
  j["parameters"] = io::scene_to_json(scene);
  return j.dump(2) + "\n";
}

void write_summary_json(const SceneModel& scene, const PlanResult& result, const std::string& file) {
  write_file_atomically(file, summary_json(scene, result));
}

// ---- OutputFolder ------------------------------------------------------------------------------

namespace {

const char* const kStagingTag = ".tandem-staging-";
const char* const kOldTag = ".tandem-old-";

/// Removes the staging (and swapped-out) siblings of `dir` whose process is gone: a run killed
/// before its commit leaves one behind.
void remove_stale_siblings(const fs::path& dir) {
  const std::string prefix = "." + dir.filename().string();
  std::error_code ec;
  for (fs::directory_iterator it(dir.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    for (const char* tag : {kStagingTag, kOldTag}) {
      if (name.rfind(prefix + tag, 0) != 0) continue;
      const long pid = std::strtol(name.c_str() + prefix.size() + std::strlen(tag), nullptr, 10);
      if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
        std::error_code ignored;
        fs::remove_all(it->path(), ignored);
      }
    }
  }
}

/// Carries the entries of `from` that the run does not own into `to`, as hard links (copies
/// across file systems), so that the previous folder stays whole until the swap.
void carry_over(const fs::path& from, const fs::path& to, const std::vector<std::string>& owned) {
  std::error_code ec;
  for (fs::directory_iterator it(from, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const bool ours = std::find(owned.begin(), owned.end(), name) != owned.end() ||
                      (name.front() == '.' && name.find(".tmp") != std::string::npos);  // write_file_atomically
    if (ours) continue;
    std::error_code copy_error;
    const auto links = fs::copy_options::recursive | fs::copy_options::copy_symlinks | fs::copy_options::create_hard_links;
    fs::copy(it->path(), to / name, links, copy_error);
    if (copy_error) fs::copy(it->path(), to / name, fs::copy_options::recursive | fs::copy_options::copy_symlinks, copy_error);
    throw_unless(!copy_error, from.string() + ": cannot carry '" + name + "' over into the new outputs: " + copy_error.message());
  }
  throw_unless(!ec, from.string() + ": cannot list the folder: " + ec.message());
}

/// Replaces `dir` by `staging` when renameat2 cannot exchange them (a file system without
/// RENAME_EXCHANGE): `dir` is moved aside first, so it is absent for a moment but never mixed.
void replace_by_two_renames(const fs::path& dir, const fs::path& staging, const std::string& shown) {
  const fs::path old = dir.parent_path() / ("." + dir.filename().string() + kOldTag + unique_suffix());
  std::error_code ec;
  fs::rename(dir, old, ec);
  throw_unless(!ec, shown + ": cannot move the previous outputs aside: " + ec.message());
  fs::rename(staging, dir, ec);
  if (ec) {
    std::error_code ignored;
    fs::rename(old, dir, ignored);
    throw Error(shown + ": cannot move the new outputs in: " + ec.message());
  }
  sync_folder(dir.parent_path());
  fs::remove_all(old, ec);
}

}  // namespace

std::vector<std::string> plan_output_files() {
  return {"trajectory.csv", "summary.json", "timing.json", "route.json", "clearance.json", "clearance.csv", "report.html"};
}

OutputFolder::OutputFolder(std::string dir, std::vector<std::string> owned_names)
    : dir_(std::move(dir)), owned_(std::move(owned_names)) {
  std::error_code ec;
  fs::path target = fs::absolute(dir_, ec).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "out/" names "out"
  if (fs::is_symlink(fs::symlink_status(target, ec))) {  // replace the folder it names, not the link
    target = fs::canonical(target, ec);
    throw_unless(!ec, dir_ + ": cannot resolve the output folder: " + ec.message());
  }
  if (fs::exists(target, ec)) {
    throw_unless(fs::is_directory(target, ec), dir_ + ": the output path exists and is not a folder");
    const fs::path folder = fs::canonical(target, ec), here = fs::current_path(ec);
    const auto [end, ignored] = std::mismatch(folder.begin(), folder.end(), here.begin(), here.end());
    throw_unless(end != folder.end(), dir_ + ": is the working folder or contains it; name an output folder of its own");
  }
  fs::create_directories(target.parent_path(), ec);
  throw_unless(!ec, dir_ + ": cannot create the parent folder: " + ec.message());
  remove_stale_siblings(target);
  const fs::path staging = target.parent_path() / ("." + target.filename().string() + kStagingTag + unique_suffix());
  fs::create_directory(staging, ec);
  throw_unless(!ec, dir_ + ": cannot create the staging folder " + staging.string() + ": " + ec.message());
  target_ = target.string();
  staging_ = staging.string();
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

void OutputFolder::add(const std::string& name, const std::string& text) {
  write_and_sync(fs::path(staging_) / name, text, (fs::path(dir_) / name).string());
}

void OutputFolder::commit() {
  throw_unless(!committed_, dir_ + ": outputs already committed");
  const fs::path target(target_), staging(staging_);
  std::error_code ec;
  if (!fs::exists(target, ec)) {
    sync_folder(staging);
    fs::rename(staging, target, ec);
    throw_unless(!ec, dir_ + ": cannot move the new outputs in: " + ec.message());
    sync_folder(target.parent_path());
    committed_ = true;
    return;
  }
  carry_over(target, staging, owned_);
  sync_folder(staging);
  if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    sync_folder(target.parent_path());
    fs::remove_all(staging, ec);  // the previous outputs, now under the staging name
    return;
  }
  const int error = errno;
  throw_unless(error == EINVAL || error == ENOSYS || error == EOPNOTSUPP,
               dir_ + ": cannot swap in the new outputs: " + errno_text(error));
  replace_by_two_renames(target, staging, dir_);
  committed_ = true;
}

}  // namespace tandem
