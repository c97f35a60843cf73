#pragma once
// Checked reading of the JSON files tandem writes (summary.json, clearance.json) when they are
// read back: every problem is one tandem::Error naming the file and the key path,
// `out/summary.json: max_abs_torque.leader[2]: expected a number or null, got "x"`.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <tandem/core/error.hpp>

namespace tandem::io_detail {

/// Reads `file` as one JSON object. @throws Error naming the file when it is missing, unreadable,
/// not JSON or not an object.
nlohmann::json read_json_object(const std::string& file);

/// A JSON value with the file and key path it was found at.
class JsonAt {
 public:
  JsonAt(const nlohmann::json& value, std::string file, std::string path = "")
      : j_(value), file_(std::move(file)), path_(std::move(path)) {}

  const nlohmann::json& value() const { return j_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& expected) const;

  bool has(const std::string& key) const { return j_.is_object() && j_.contains(key); }
  /// The member `key`; a missing member fails with "missing (expected <expected>)".
  JsonAt at(const std::string& key, const std::string& expected = "a value") const;
  JsonAt at(std::size_t index) const;

  double number() const;
  /// A number, or null for what summary.json writes as null (infinite, NaN): `null_value`.
  double number_or(double null_value) const;
  long long integer() const;
  bool boolean() const;
  std::string string() const;
  /// The entries of a list (of any size when `size` is npos).
  std::vector<JsonAt> list(std::size_t size = std::string::npos) const;
  std::vector<double> numbers(std::size_t size, double null_value = std::numeric_limits<double>::quiet_NaN()) const;

 private:
  const nlohmann::json& j_;
  std::string file_, path_;
};

}  // namespace tandem::io_detail
