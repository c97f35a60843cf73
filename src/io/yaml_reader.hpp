#pragma once
// A strict reader over a yaml-cpp node: it knows its key path (`robots[1].arm.links[0]`) and the
// name of the source, turns every problem into one tandem::Error of the form
// `<source>: <key.path>: expected <what>, got <value>`, and remembers which keys of a mapping
// were asked for, so that `finish()` can reject the keys nobody asked for (typos).

#include <yaml-cpp/yaml.h>

#include <array>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <tandem/model/names.hpp>

namespace tandem::io_detail {

/// What a number must satisfy besides being finite; `description` goes into the message.
struct NumberRule {
  double lower = -std::numeric_limits<double>::infinity();
  bool lower_inclusive = true;
  const char* description = "a finite number";
  double upper = std::numeric_limits<double>::infinity();  ///< always inclusive
  bool accepts(double value) const { return (lower_inclusive ? value >= lower : value > lower) && value <= upper; }
};

inline constexpr NumberRule kAnyNumber{};
inline constexpr NumberRule kPositive{0.0, false, "a positive number"};
inline constexpr NumberRule kNonNegative{0.0, true, "a non-negative number"};

class YamlReader {
 public:
  /// A reader at the root of a document read from `source` (used in messages only).
  YamlReader(YAML::Node node, std::string source);

  const std::string& path() const { return path_; }
  const std::string& source() const { return *source_; }
  const YAML::Node& node() const { return node_; }

  /// Throws `<source>: <path>: expected <expected>, got <got>`.
  [[noreturn]] void fail(const std::string& expected, const std::string& got) const;
  /// The same with `got` = this node's value as written.
  [[noreturn]] void fail(const std::string& expected) const;
  /// Throws for the key path `<path>.<subpath>` (which need not exist in the document).
  [[noreturn]] void fail_at(const std::string& subpath, const std::string& expected, const std::string& got) const;

  // ---- this node as a value ----
  double as_number(const NumberRule& rule = kAnyNumber) const;
  long long as_integer() const;
  std::string as_string() const;
  bool as_bool() const;
  /// The elements of a sequence of `min_size..max_size` entries.
  std::vector<YamlReader> as_list(size_t min_size = 0, size_t max_size = kUnbounded) const;
  /// A sequence of exactly `size` numbers (or `min_size..max_size` with the second overload).
  std::vector<double> as_numbers(size_t size, const NumberRule& rule = kAnyNumber) const;
  std::vector<double> as_numbers(size_t min_size, size_t max_size, const NumberRule& rule) const;
  /// The value of a string out of `choices` (`{"literal", kLiteral}, ...`).
  template <typename Enum>
  Enum as_choice(std::initializer_list<std::pair<const char*, Enum>> choices) const;
  /// The value of a string out of a name table of tandem/model/names.hpp.
  template <typename Enum, size_t N>
  Enum as_choice(const std::array<EnumName<Enum>, N>& table) const;
  bool is_mapping() const { return node_.IsMap(); }

  // ---- this node as a mapping; each key asked for counts as allowed for finish() ----
  bool has(const std::string& key);
  /// The child at `key`; a missing key fails with "expected <expected_if_missing>".
  YamlReader required(const std::string& key, const std::string& expected_if_missing);
  std::optional<YamlReader> optional(const std::string& key);
  /// A required / optional child that must be a mapping.
  YamlReader map(const std::string& key);
  std::optional<YamlReader> optional_map(const std::string& key);

  double number(const std::string& key, const NumberRule& rule = kAnyNumber);
  double number_or(const std::string& key, double fallback, const NumberRule& rule = kAnyNumber);
  std::string string(const std::string& key);
  bool bool_or(const std::string& key, bool fallback);

  /// Rejects keys that were never asked for, duplicate keys and non-string keys.
  void finish() const;

  static constexpr size_t kUnbounded = std::numeric_limits<size_t>::max();

 private:
  YamlReader(YAML::Node node, std::string path, std::shared_ptr<const std::string> source);
  YamlReader child(const YAML::Node& node, const std::string& key) const;
  void expect_mapping() const;
  /// The text of a plain (unquoted) scalar, or a failure with `expected`.
  std::string plain_scalar(const std::string& expected) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<const std::string> source_;
  std::set<std::string> asked_;
  std::vector<std::string> asked_in_order_;
  mutable bool mapping_checked_ = false;
};

/// The node as written, shortened for messages: `-0.5`, `"abc"`, `[1, 2]`, `{a: 1}`.
std::string describe(const YAML::Node& node);
/// describe(node), and for a sequence its size: `[0] (1 entry)`.
std::string describe_with_size(const YAML::Node& node);
/// A number as messages show it: six significant digits (`%.6g`).
std::string format_number(double value);

template <typename Enum>
Enum YamlReader::as_choice(std::initializer_list<std::pair<const char*, Enum>> choices) const {
  std::string allowed;
  for (const auto& [name, value] : choices) allowed += (allowed.empty() ? "" : ", ") + std::string(name);
  const std::string expected = "one of " + allowed;
  if (!node_.IsScalar()) fail(expected);
  const std::string text = node_.Scalar();
  for (const auto& [name, value] : choices)
    if (text == name) return value;
  fail(expected);
}

template <typename Enum, size_t N>
Enum YamlReader::as_choice(const std::array<EnumName<Enum>, N>& table) const {
  const std::string expected = "one of " + joined_names(table);
  if (!node_.IsScalar()) fail(expected);
  if (const std::optional<Enum> value = value_named(table, node_.Scalar())) return *value;
  fail(expected);
}

}  // namespace tandem::io_detail
