#include "io/json_access.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace tandem::io_detail {

nlohmann::json read_json_object(const std::string& file) {
  std::error_code ec;
  throw_unless(std::filesystem::is_regular_file(file, ec), file + ": missing (no such file)");
  std::ifstream in(file, std::ios::binary);
  throw_unless(static_cast<bool>(in), file + ": cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  throw_unless(!in.bad(), file + ": read failed");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw Error(file + ": not valid JSON: " + e.what());
  }
  throw_unless(j.is_object(), file + ": expected a JSON object at the top level");
  return j;
}

void JsonAt::fail(const std::string& expected) const {
  throw Error(file_ + ": " + (path_.empty() ? std::string("(top level)") : path_) + ": expected " + expected +
              ", got " + j_.dump().substr(0, 60));
}

JsonAt JsonAt::at(const std::string& key, const std::string& expected) const {
  if (!j_.is_object()) fail("an object");
  const std::string p = path_.empty() ? key : path_ + "." + key;
  if (!j_.contains(key)) throw Error(file_ + ": " + p + ": missing (expected " + expected + ")");
  return {j_.at(key), file_, p};
}

JsonAt JsonAt::at(std::size_t index) const { return {j_.at(index), file_, path_ + "[" + std::to_string(index) + "]"}; }

double JsonAt::number() const {
  if (!j_.is_number()) fail("a number");
  return j_.get<double>();
}

double JsonAt::number_or(double null_value) const {
  if (j_.is_null()) return null_value;
  if (!j_.is_number()) fail("a number or null");
  return j_.get<double>();
}

long long JsonAt::integer() const {
  if (!j_.is_number_integer()) fail("an integer");
  return j_.get<long long>();
}

bool JsonAt::boolean() const {
  if (!j_.is_boolean()) fail("true or false");
  return j_.get<bool>();
}

std::string JsonAt::string() const {
  if (!j_.is_string()) fail("a string");
  return j_.get<std::string>();
}

std::vector<JsonAt> JsonAt::list(std::size_t size) const {
  if (!j_.is_array() || (size != std::string::npos && j_.size() != size))
    fail(size == std::string::npos ? std::string("a list") : "a list of " + std::to_string(size) + " entries");
  std::vector<JsonAt> entries;
  for (std::size_t k = 0; k < j_.size(); ++k) entries.push_back(at(k));
  return entries;
}

std::vector<double> JsonAt::numbers(std::size_t size, double null_value) const {
  if (!j_.is_array() || j_.size() != size) fail("a list of " + std::to_string(size) + " numbers");
  std::vector<double> v;
  for (const JsonAt& e : list()) v.push_back(e.number_or(null_value));
  return v;
}

}  // namespace tandem::io_detail
