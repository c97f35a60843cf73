#pragma once
// Text of the sweep's CSV files (sweep.csv, tasks.csv): numbers that read back exactly, RFC 4180
// fields.

#include <charconv>
#include <cmath>
#include <string>

namespace tandem::sweep::csv {

/// The shortest text that reads back as the same double; empty for NaN.
inline std::string number(double v) {
  if (std::isnan(v)) return "";
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, end);
}

/// RFC 4180: quoted when it holds a comma, a quote or a line break; quotes doubled.
inline std::string field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace tandem::sweep::csv
