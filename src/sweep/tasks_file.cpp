// tasks.csv: the units of a sweep as text, written before planning and read back by
// `tandem sweep --tasks` (a batch engine hands a share of the file to each machine).

#include <tandem/sweep/sweep.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

#include "sweep/csv_text.hpp"
#include <tandem/core/error.hpp>
#include <tandem/model/names.hpp>

namespace tandem::sweep {
namespace {

constexpr std::array<const char*, 14> kColumns{"task",    "method",   "timing",  "penalties", "gains",
                                                "reading", "seed",     "attempts", "start_x",   "start_y",
                                                "start_phi", "goal_x", "goal_y",  "goal_phi"};

template <class T>
std::string name_or_empty(const std::optional<T>& v, const char* (*name)(T)) {
  return v ? name(*v) : "";
}

std::string on_off(const std::optional<bool>& v) { return v ? (*v ? "on" : "off") : ""; }

/// Where a field of tasks.csv is, for messages: "FILE line L, column C".
struct Place {
  const std::string& file;
  int line;
  std::string column;
  std::string text() const { return file + " line " + std::to_string(line) + ", column " + column; }
};

[[noreturn]] void bad(const Place& at, const std::string& value, const std::string& expected) {
  throw Error(at.text() + ": '" + value + "' is not " + expected);
}

template <class Int>
Int integer(const Place& at, const std::string& value, Int min) {
  Int v{};
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (value.empty() || ec != std::errc() || end != value.data() + value.size() || v < min)
    bad(at, value, "an integer >= " + std::to_string(min));
  return v;
}

double finite(const Place& at, const std::string& value) {
  double v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (value.empty() || ec != std::errc() || end != value.data() + value.size() || !std::isfinite(v))
    bad(at, value, "a finite number");
  return v;
}

template <class Enum, std::size_t N>
std::optional<Enum> named(const Place& at, const std::string& value, const std::array<EnumName<Enum>, N>& table) {
  if (value.empty()) return std::nullopt;
  if (auto v = value_named(table, value)) return v;
  bad(at, value, "one of " + joined_names(table) + " (or empty: as in the scene)");
}

/// Three empty fields (the scene's pose) or three finite numbers.
std::optional<Eigen::Vector3d> pose(const std::vector<std::string>& f, std::size_t first, const std::string& file,
                                    int line) {
  if (f[first].empty() && f[first + 1].empty() && f[first + 2].empty()) return std::nullopt;
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = finite({file, line, kColumns[first + i]}, f[first + i]);
  return p;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else out.back() += c;
  }
  return out;
}

SweepTask parse_unit(const std::vector<std::string>& f, const std::string& file, int line) {
  const auto at = [&](std::size_t c) { return Place{file, line, kColumns[c]}; };
  SweepTask t;
  t.index = integer<int>(at(0), f[0], 0);
  TaskOverrides& o = t.overrides;
  o.method = named(at(1), f[1], kMethodNames);
  o.timing = named(at(2), f[2], kTimingModeNames);
  if (f[3] == "on" || f[3] == "off") o.penalties = f[3] == "on";
  else if (!f[3].empty()) bad(at(3), f[3], "on, off (or empty: as in the scene)");
  o.gains = named(at(4), f[4], kGainModeNames);
  o.reading = named(at(5), f[5], kGainReadingNames);
  t.seed = integer<std::uint64_t>(at(6), f[6], 0);
  t.attempts = integer<int>(at(7), f[7], 1);
  o.start_W = pose(f, 8, file, line);
  o.goal_W = pose(f, 11, file, line);
  return t;
}

}  // namespace

std::string tasks_csv(const std::vector<SweepTask>& units) {
  std::ostringstream out;
  for (std::size_t c = 0; c < kColumns.size(); ++c) out << (c ? "," : "") << kColumns[c];
  out << '\n';
  const auto pose_text = [&](const std::optional<Eigen::Vector3d>& p) {
    for (int i = 0; i < 3; ++i) out << ',' << (p ? csv::number((*p)[i]) : "");
  };
  for (const SweepTask& t : units) {
    const TaskOverrides& o = t.overrides;
    out << t.index << ',' << name_or_empty(o.method, method_name) << ',' << name_or_empty(o.timing, timing_mode_name)
        << ',' << on_off(o.penalties) << ',' << name_or_empty(o.gains, gain_mode_name) << ','
        << name_or_empty(o.reading, gain_reading_name) << ',' << t.seed << ',' << t.attempts;
    pose_text(o.start_W);
    pose_text(o.goal_W);
    out << '\n';
  }
  return out.str();
}

std::vector<SweepTask> read_tasks_csv(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  std::string header;
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    if (c) header += ',';
    header += kColumns[c];
  }
  throw_unless(std::getline(in, line) && (line == header || line == header + "\r"),
               file + " line 1: expected the header of tasks.csv '" + header + "', got '" + line + "'");
  std::vector<SweepTask> units;
  std::set<std::string> units_seen;
  for (int number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line);
    throw_unless(f.size() == kColumns.size(), file + " line " + std::to_string(number) + ": expected " +
                                                  std::to_string(kColumns.size()) + " fields, got " +
                                                  std::to_string(f.size()));
    units.push_back(parse_unit(f, file, number));
    const std::string key = f[0] + "," + f[1] + "," + f[2];
    throw_unless(units_seen.insert(key).second, file + " line " + std::to_string(number) + ": task " + f[0] +
                                                    " with method '" + f[1] + "' and timing '" + f[2] +
                                                    "' is listed twice (a unit is one row)");
  }
  throw_unless(!units.empty(), file + ": no task (a header and at least one row expected)");
  return units;
}

}  // namespace tandem::sweep
