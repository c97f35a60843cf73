// Parser of the tiny number language of scene files (see number_expression.hpp).

#include "io/number_expression.hpp"

#include <charconv>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

namespace tandem::io_detail {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

void skip_spaces(std::string_view text, size_t& at) {
  while (at < text.size() && (text[at] == ' ' || text[at] == '\t')) ++at;
}

size_t count_digits(std::string_view text, size_t at) {
  size_t n = 0;
  while (at + n < text.size() && is_digit(text[at + n])) ++n;
  return n;
}

/// Reads an unsigned decimal literal (`12`, `0.5`, `.5`, `5.`, `1e-8`) or `pi` at `at`.
std::optional<double> read_factor(std::string_view text, size_t& at) {
  if (text.substr(at, 2) == "pi") {
    at += 2;
    return std::numbers::pi;
  }
  const size_t begin = at;
  const size_t integer_digits = count_digits(text, at);
  at += integer_digits;
  size_t fraction_digits = 0;
  if (at < text.size() && text[at] == '.') {
    fraction_digits = count_digits(text, at + 1);
    at += 1 + fraction_digits;
  }
  if (integer_digits + fraction_digits == 0) return std::nullopt;
  if (at < text.size() && (text[at] == 'e' || text[at] == 'E')) {
    size_t p = at + 1;
    if (p < text.size() && (text[p] == '+' || text[p] == '-')) ++p;
    const size_t exponent_digits = count_digits(text, p);
    if (exponent_digits == 0) return std::nullopt;
    at = p + exponent_digits;
  }
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data() + begin, text.data() + at, value);
  if (error == std::errc::result_out_of_range) {
    // Too large (infinity, rejected later as non-finite) or too small (zero). A literal this far
    // out is tiny when its exponent is negative or its integer part is zero.
    const std::string_view token = text.substr(begin, at - begin);
    const size_t e = token.find_first_of("eE");
    const std::string_view integer_part = token.substr(0, std::min(e, token.find('.')));
    const bool tiny = e != std::string_view::npos ? token[e + 1] == '-'
                                                  : integer_part.find_first_not_of('0') == std::string_view::npos;
    return tiny ? 0.0 : HUGE_VAL;
  }
  if (error != std::errc() || end != text.data() + at) return std::nullopt;
  return value;
}

}  // namespace

std::optional<double> parse_number_expression(const std::string& text) {
  const std::string_view s(text);
  size_t at = 0;
  skip_spaces(s, at);
  bool negative = false;
  if (at < s.size() && s[at] == '-') {
    negative = true;
    ++at;
    skip_spaces(s, at);
  }
  std::optional<double> value = read_factor(s, at);
  if (!value) return std::nullopt;
  double result = *value;
  for (;;) {
    skip_spaces(s, at);
    if (at == s.size()) break;
    const char op = s[at];
    if (op != '*' && op != '/') return std::nullopt;
    ++at;
    skip_spaces(s, at);
    value = read_factor(s, at);
    if (!value) return std::nullopt;
    result = op == '*' ? result * *value : result / *value;
  }
  return negative ? -result : result;
}

std::optional<long long> parse_integer(const std::string& text) {
  long long value = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first == last) return std::nullopt;
  const auto [end, error] = std::from_chars(first, last, value);
  if (error != std::errc() || end != last) return std::nullopt;
  return value;
}

}  // namespace tandem::io_detail
