#pragma once
/// @file
/// The one exception type of tandem: invalid input (a malformed scene, a bad file, an impossible
/// parameter). Expected outcomes (did not converge, limit exceeded, start in collision) are
/// statuses in results, never exceptions. Only the CLI and the service catch.

#include <stdexcept>
#include <string>

namespace tandem {

/// Invalid input. The message names the file (when there is one), the key path or field, what
/// was expected and what was found, e.g.
/// `scenes/a.yaml: robots[1].arm.links[0].length_m: expected a positive number, got -0.5`.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A broken internal invariant: a bug in tandem, not in the input (src/core/check.hpp,
/// TANDEM_CHECK). The CLI exits with 3, the service answers 500.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& message) : std::logic_error(message) {}
};

/// Throws tandem::Error with `message` unless `condition` holds (user-input checks).
inline void throw_unless(bool condition, const std::string& message) {
  if (!condition) throw Error(message);
}

}  // namespace tandem
