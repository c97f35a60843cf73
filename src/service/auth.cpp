#include "service/auth.hpp"

#include <fstream>
#include <openssl/crypto.h>
#include <openssl/sha.h>
#include <sstream>

#include <tandem/core/error.hpp>

namespace tandem::service {
namespace {

constexpr std::size_t kMinTokenLength = 16;
constexpr std::size_t kMaxTokenLength = 4096;

std::array<unsigned char, 32> sha256(const std::string& text) {
  std::array<unsigned char, 32> digest{};
  SHA256(reinterpret_cast<const unsigned char*>(text.data()), text.size(), digest.data());
  return digest;
}

std::string trimmed(const std::string& text) {
  const std::size_t begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r\n") - begin + 1);
}

}  // namespace

BearerToken::BearerToken(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  throw_unless(static_cast<bool>(in), "--auth-token-file: cannot read '" + file + "'");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string token = trimmed(text.str());
  throw_unless(token.size() >= kMinTokenLength && token.size() <= kMaxTokenLength,
               "--auth-token-file: '" + file + "': expected a token of 16 to 4096 characters, got " +
                   std::to_string(token.size()));
  for (const char c : token)
    throw_unless(c > ' ' && c < 127, "--auth-token-file: '" + file + "': expected printable ASCII without spaces in the token");
  digest_ = sha256(token);
}

bool BearerToken::accepts(const std::string& authorization) const {
  const std::string scheme = "Bearer ";
  const bool has_scheme = authorization.size() > scheme.size() && authorization.compare(0, scheme.size(), scheme) == 0;
  const std::array<unsigned char, 32> given = sha256(has_scheme ? authorization.substr(scheme.size()) : std::string());
  return CRYPTO_memcmp(given.data(), digest_.data(), digest_.size()) == 0 && has_scheme;
}

}  // namespace tandem::service
