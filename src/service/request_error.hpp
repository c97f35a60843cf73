#pragma once
// A request the service refuses: the HTTP status, a stable machine-readable code and a message
// naming the problem. Thrown by request parsing and the plan service, caught by the HTTP glue
// only, which answers `{"error": {"code": code, "message": message}}`.

#include <stdexcept>
#include <string>

namespace tandem::service {

class RequestError : public std::runtime_error {
 public:
  RequestError(int status, std::string code, const std::string& message)
      : std::runtime_error(message), status_(status), code_(std::move(code)) {}
  int status() const { return status_; }
  const std::string& code() const { return code_; }

 private:
  int status_;
  std::string code_;
};

}  // namespace tandem::service
