#pragma once
// Bearer-token authentication of the service (--auth-token-file): the token is read once at
// start; a request passes when its `Authorization: Bearer <token>` header holds it. The
// comparison takes the same time whatever the token sent (SHA-256 digests of both compared with
// OpenSSL's CRYPTO_memcmp), so that timing tells nothing about the token.

#include <array>
#include <string>

namespace tandem::service {

class BearerToken {
 public:
  /// Reads the token from `file` (one line; surrounding whitespace dropped).
  /// @throws Error naming the file when it cannot be read or the token is shorter than 16
  ///         characters or holds characters other than printable ASCII.
  explicit BearerToken(const std::string& file);

  /// Whether the value of an Authorization header carries the token.
  bool accepts(const std::string& authorization) const;

 private:
  std::array<unsigned char, 32> digest_{};
};

}  // namespace tandem::service
