#pragma once
// Developer invariants (as Drake's DRAKE_DEMAND): a broken one is a bug in tandem, never an
// input error, and surfaces as tandem::InternalError (exit 3 in the CLI, HTTP 500 in the service).

#include <string>

#include <tandem/core/error.hpp>

/// Throws tandem::InternalError naming the condition, the place and `message` unless `condition`.
#define TANDEM_CHECK(condition, message)                                                             \
  do {                                                                                               \
    if (!(condition))                                                                                \
      throw ::tandem::InternalError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + ": " + \
                                    #condition + " failed: " + (message));                           \
  } while (false)
