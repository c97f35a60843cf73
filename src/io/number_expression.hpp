#pragma once
// The tiny number language of scene files: a decimal number or `pi`, several of them joined by
// `*` and `/` (evaluated left to right), with an optional leading minus. Examples: `0.5`,
// `1e-8`, `pi`, `-pi/2`, `2*pi/5`, `1.5*pi`. Nothing else: no `+`, no parentheses, no names.

#include <optional>
#include <string>

namespace tandem::io_detail {

/// The value of `text`, or nullopt when `text` is not in the language. The result may be
/// non-finite (`1e999`, `1/0`); the caller checks finiteness.
std::optional<double> parse_number_expression(const std::string& text);

/// An integer written in decimal with an optional leading minus (`0`, `-3`), or nullopt.
std::optional<long long> parse_integer(const std::string& text);

}  // namespace tandem::io_detail
