// Strict YAML reading with key paths (see yaml_reader.hpp).

#include "io/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include <tandem/core/error.hpp>

#include "io/number_expression.hpp"

namespace tandem::io_detail {
namespace {

constexpr size_t kMaxDescribedLength = 80;

std::string quoted(const std::string& text) { return "'" + text + "'"; }

bool is_yaml_non_finite(const std::string& text) {
  static const std::set<std::string> spellings = {".nan", ".NaN", ".NAN", ".inf",  ".Inf",  ".INF",
                                                  "-.inf", "-.Inf", "-.INF", "+.inf", "+.Inf", "+.INF"};
  return spellings.count(text) > 0;
}

std::string entries(size_t n) { return std::to_string(n) + (n == 1 ? " entry" : " entries"); }

std::string list_expectation(size_t min_size, size_t max_size) {
  if (min_size == max_size) return "a list of " + entries(min_size);
  if (max_size == YamlReader::kUnbounded) {
    return min_size == 0 ? std::string("a list") : "a list of at least " + entries(min_size);
  }
  return "a list of " + std::to_string(min_size) + " to " + entries(max_size);
}

/// Levenshtein distance of two short keys.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string scalar_as_written(const YAML::Node& node) {
  return node.Tag() == "!" ? "\"" + node.Scalar() + "\"" : node.Scalar();  // "!": it was quoted
}

/// Appends `node` in flow style (`[1, {a: 2}]`, whatever style it was written in) until `text`
/// is longer than `limit`: a message shows the start of a large node without writing it all.
void append_flow(const YAML::Node& node, std::string& text, size_t limit) {
  if (node.IsScalar()) {
    text += scalar_as_written(node);
    return;
  }
  if (!node.IsSequence() && !node.IsMap()) {
    text += "~";
    return;
  }
  text += node.IsMap() ? "{" : "[";
  bool first = true;
  for (const auto& entry : node) {
    if (text.size() > limit) return;
    text += first ? "" : ", ";
    first = false;
    if (node.IsMap()) {
      append_flow(entry.first, text, limit);
      text += ": ";
      append_flow(entry.second, text, limit);
    } else {
      append_flow(entry, text, limit);
    }
  }
  text += node.IsMap() ? "}" : "]";
}

}  // namespace

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing (the key is missing)";
  if (node.IsNull()) return "an empty value";
  std::string text;
  append_flow(node, text, kMaxDescribedLength);
  if (text.size() > kMaxDescribedLength) {
    std::size_t cut = kMaxDescribedLength - 3;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
    text = text.substr(0, cut) + "...";
  }
  return text;
}

std::string describe_with_size(const YAML::Node& node) {
  return node.IsSequence() ? describe(node) + " (" + entries(node.size()) + ")" : describe(node);
}

std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

YamlReader::YamlReader(YAML::Node node, std::string source)
    : YamlReader(std::move(node), "", std::make_shared<const std::string>(std::move(source))) {}

YamlReader::YamlReader(YAML::Node node, std::string path, std::shared_ptr<const std::string> source)
    : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {}

void YamlReader::fail(const std::string& expected, const std::string& got) const {
  throw Error(*source_ + ": " + (path_.empty() ? std::string("(top level)") : path_) + ": expected " + expected +
              ", got " + got);
}

void YamlReader::fail(const std::string& expected) const { fail(expected, describe(node_)); }

void YamlReader::fail_at(const std::string& subpath, const std::string& expected, const std::string& got) const {
  child(YAML::Node(YAML::NodeType::Undefined), subpath).fail(expected, got);
}

YamlReader YamlReader::child(const YAML::Node& node, const std::string& key) const {
  return YamlReader(node, path_.empty() ? key : path_ + "." + key, source_);
}

std::string YamlReader::plain_scalar(const std::string& expected) const {
  // A quoted scalar ("0.5") is a string, never a number or a boolean.
  if (!node_.IsScalar() || node_.Tag() == "!") fail(expected);
  return node_.Scalar();
}

double YamlReader::as_number(const NumberRule& rule) const {
  const std::string text = plain_scalar(rule.description);
  if (is_yaml_non_finite(text)) fail(rule.description, text + " (not a finite number)");
  const std::optional<double> value = parse_number_expression(text);
  if (!value) {
    fail(std::string(rule.description) + " (a decimal number or pi, optionally joined by * and /, as in -2*pi/5)");
  }
  if (!std::isfinite(*value)) fail(rule.description, text + " (not a finite number)");
  if (!rule.accepts(*value)) fail(rule.description);
  return *value;
}

long long YamlReader::as_integer() const {
  const std::optional<long long> value = parse_integer(plain_scalar("an integer"));
  if (!value) fail("an integer");
  return *value;
}

std::string YamlReader::as_string() const {
  if (!node_.IsScalar()) fail("a string");
  return node_.Scalar();
}

bool YamlReader::as_bool() const {
  const std::string text = plain_scalar("true or false");
  if (text == "true") return true;
  if (text == "false") return false;
  fail("true or false");
}

std::vector<YamlReader> YamlReader::as_list(size_t min_size, size_t max_size) const {
  const std::string expected = list_expectation(min_size, max_size);
  if (!node_.IsSequence()) fail(expected);
  if (node_.size() < min_size || node_.size() > max_size) {
    fail(expected, describe_with_size(node_));
  }
  std::vector<YamlReader> elements;
  elements.reserve(node_.size());
  for (size_t i = 0; i < node_.size(); ++i) {
    elements.push_back(YamlReader(node_[i], path_ + "[" + std::to_string(i) + "]", source_));
  }
  return elements;
}

std::vector<double> YamlReader::as_numbers(size_t size, const NumberRule& rule) const {
  return as_numbers(size, size, rule);
}

std::vector<double> YamlReader::as_numbers(size_t min_size, size_t max_size, const NumberRule& rule) const {
  std::vector<double> values;
  for (const YamlReader& element : as_list(min_size, max_size)) values.push_back(element.as_number(rule));
  return values;
}

void YamlReader::expect_mapping() const {
  if (mapping_checked_) return;
  if (!node_.IsMap()) fail("a mapping (key: value pairs)");
  std::map<std::string, int> seen;
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) fail("string keys", describe(entry.first));
    const std::string& key = entry.first.Scalar();
    if (++seen[key] == 2) child(entry.second, key).fail("each key at most once", "a repeated key " + quoted(key));
  }
  mapping_checked_ = true;
}

bool YamlReader::has(const std::string& key) {
  expect_mapping();
  if (asked_.insert(key).second) asked_in_order_.push_back(key);
  return std::as_const(node_)[key].IsDefined();
}

YamlReader YamlReader::required(const std::string& key, const std::string& expected_if_missing) {
  if (!has(key)) {
    // A missing key is often a misspelt one: point at a present key that is close to it.
    std::string got = describe(YAML::Node(YAML::NodeType::Undefined));
    for (const auto& entry : node_) {
      const std::string& present = entry.first.Scalar();
      if (asked_.count(present) == 0 && edit_distance(present, key) <= std::max<size_t>(2, key.size() / 4)) {
        got.back() = ';';
        got += " is the key " + quoted(present) + " a misspelling?)";
        break;
      }
    }
    fail_at(key, expected_if_missing, got);
  }
  return child(std::as_const(node_)[key], key);
}

std::optional<YamlReader> YamlReader::optional(const std::string& key) {
  if (!has(key)) return std::nullopt;
  return child(std::as_const(node_)[key], key);
}

YamlReader YamlReader::map(const std::string& key) {
  YamlReader value = required(key, "a mapping (key: value pairs)");
  value.expect_mapping();
  return value;
}

std::optional<YamlReader> YamlReader::optional_map(const std::string& key) {
  std::optional<YamlReader> value = optional(key);
  if (value) value->expect_mapping();
  return value;
}

double YamlReader::number(const std::string& key, const NumberRule& rule) {
  return required(key, rule.description).as_number(rule);
}

double YamlReader::number_or(const std::string& key, double fallback, const NumberRule& rule) {
  const std::optional<YamlReader> value = optional(key);
  return value ? value->as_number(rule) : fallback;
}

std::string YamlReader::string(const std::string& key) { return required(key, "a string").as_string(); }

bool YamlReader::bool_or(const std::string& key, bool fallback) {
  const std::optional<YamlReader> value = optional(key);
  return value ? value->as_bool() : fallback;
}

void YamlReader::finish() const {
  expect_mapping();
  std::string allowed;
  for (const std::string& key : asked_in_order_) allowed += (allowed.empty() ? "" : ", ") + key;
  for (const auto& entry : node_) {
    const std::string& key = entry.first.Scalar();
    if (asked_.count(key) == 0) {
      child(entry.second, key).fail(allowed.empty() ? "no keys here" : "one of the keys " + allowed,
                                    "an unknown key " + quoted(key));
    }
  }
}

}  // namespace tandem::io_detail
