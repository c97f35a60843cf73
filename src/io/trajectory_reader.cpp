// Reads trajectory.csv files (tandem's own or another planner's) for clearance reports and the
// visual report.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <tandem/core/error.hpp>
#include <tandem/io/outputs.hpp>

namespace tandem {
namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double parse_cell(const std::string& file, int row, const std::string& column, const std::string& text) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw Error(file + ": row " + std::to_string(row) + ", column '" + column + "': expected a finite number, got '" +
              text + "'");
}

}  // namespace

std::vector<TrajectorySample> read_trajectory_csv(const SceneModel& scene, const std::string& file) {
  std::ifstream in(file);
  throw_unless(static_cast<bool>(in), file + ": cannot open the trajectory file");
  std::string line;
  throw_unless(static_cast<bool>(std::getline(in, line)), file + ": empty trajectory file (no header row)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const auto header = split_csv_line(line);
  std::map<std::string, int> index;
  for (int c = 0; c < static_cast<int>(header.size()); ++c) index[header[c]] = c;
  const auto all = trajectory_columns(scene);
  auto column = [&](const std::string& name, bool required) {
    const auto it = index.find(name);
    throw_unless(!required || it != index.end(), file + ": header: missing required column '" + name + "'");
    return it == index.end() ? -1 : it->second;
  };
  const int n = scene.coordinate_count();
  std::vector<int> q_cols, qd_cols, qdd_cols;
  for (const std::string& name : all) {
    if (name == "t" || name.find(".u") != std::string::npos || name.find(".w") != std::string::npos || name.rfind("obj.", 0) == 0 || name.rfind("ref.", 0) == 0 || name == "w_total") continue;
    const bool ddot = name.size() > 5 && name.compare(name.size() - 5, 5, "_ddot") == 0;
    const bool dot = !ddot && name.size() > 4 && name.compare(name.size() - 4, 4, "_dot") == 0;
    (ddot ? qdd_cols : dot ? qd_cols : q_cols).push_back(column(name, !ddot));
  }
  const int t_col = column("t", true);
  // Torques, manipulability, w_total and the object pose: read when every one of their columns is
  // there (another planner's file may have none of them).
  std::vector<int> u_cols, w_cols, tail_cols;
  for (int i = 0; i < scene.robot_count(); ++i) {
    const std::string p = "r" + std::to_string(i + 1) + ".";
    for (int k = 1; k <= scene.robots[i].control_count(); ++k) u_cols.push_back(column(p + "u" + std::to_string(k), false));
    w_cols.push_back(column(p + "w", false));
  }
  for (const char* name : {"w_total", "obj.x", "obj.y", "obj.phi"}) tail_cols.push_back(column(name, false));
  std::vector<int> reference_cols;
  for (const char* name : {"ref.x", "ref.y", "ref.phi"}) reference_cols.push_back(column(name, false));
  const auto all_present = [](const std::vector<int>& cols) {
    return std::all_of(cols.begin(), cols.end(), [](int c) { return c >= 0; });
  };
  const bool has_u = all_present(u_cols), has_w = all_present(w_cols), has_tail = all_present(tail_cols);
  const bool has_reference = all_present(reference_cols);
  const auto read_into = [&](Eigen::VectorXd& v, const std::vector<int>& cols, const std::vector<std::string>& cells, int row) {
    v.resize(static_cast<Eigen::Index>(cols.size()));
    for (size_t k = 0; k < cols.size(); ++k) v[k] = parse_cell(file, row, header[cols[k]], cells[cols[k]]);
  };
  std::vector<TrajectorySample> samples;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto cells = split_csv_line(line);
    throw_unless(cells.size() == header.size(), file + ": row " + std::to_string(row) + ": expected " +
                                                    std::to_string(header.size()) + " cells, got " + std::to_string(cells.size()));
    TrajectorySample s;
    s.t = parse_cell(file, row, "t", cells[t_col]);
    s.q.resize(n);
    s.qd.resize(n);
    s.qdd.setZero(n);
    for (int k = 0; k < n; ++k) {
      s.q[k] = parse_cell(file, row, header[q_cols[k]], cells[q_cols[k]]);
      s.qd[k] = parse_cell(file, row, header[qd_cols[k]], cells[qd_cols[k]]);
      if (qdd_cols[k] >= 0) s.qdd[k] = parse_cell(file, row, header[qdd_cols[k]], cells[qdd_cols[k]]);
    }
    if (has_u) read_into(s.u, u_cols, cells, row);
    if (has_w) read_into(s.w, w_cols, cells, row);
    if (has_tail) {
      Eigen::VectorXd tail;
      read_into(tail, tail_cols, cells, row);
      s.w_total = tail[0];
      s.object_pose = tail.tail<3>();
    }
    if (has_reference) {
      Eigen::VectorXd reference;
      read_into(reference, reference_cols, cells, row);
      s.reference_pose = reference;
    }
    throw_unless(samples.empty() || s.t > samples.back().t,
                 file + ": row " + std::to_string(row) + ": time must increase, got t = " + cells[t_col]);
    samples.push_back(std::move(s));
  }
  throw_unless(!samples.empty(), file + ": no samples after the header");
  return samples;
}

}  // namespace tandem
