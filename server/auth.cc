#include "server/auth.h"

#include <cctype>
#include <cstdio>
#include <fstream>
#include <random>

namespace wheelwear::server {

std::string BearerToken(const grpc::ServerContextBase& context) {
  const auto& md = context.client_metadata();
  const auto it = md.find("authorization");
  if (it == md.end()) return "";
  const std::string_view value(it->second.data(), it->second.size());
  // The scheme's name is case-insensitive (RFC 7235 section 2.1, as RFC 6750 uses it), and one
  // or more spaces follow it.
  constexpr std::string_view kScheme = "bearer";
  if (value.size() <= kScheme.size()) return "";
  for (size_t i = 0; i < kScheme.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(value[i])) != kScheme[i]) return "";
  }
  const size_t start = value.find_first_not_of(' ', kScheme.size());
  if (start == kScheme.size() || start == std::string_view::npos) return "";
  return std::string(value.substr(start));
}

bool SameToken(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;  // no early exit
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string NewToken() {
  std::random_device rd;
  std::string token;
  for (int i = 0; i < 4; ++i) {
    char part[9];
    std::snprintf(part, sizeof part, "%08x", rd());
    token += part;
  }
  return token;
}

bool LoadTokenFile(const std::string& path, std::vector<std::string>* tokens, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "--auth-token-file: cannot read " + path;
    return false;
  }
  for (std::string line; std::getline(in, line);) {
    const size_t a = line.find_first_not_of(" \t\r");
    if (a == std::string::npos || line[a] == '#') continue;
    const size_t b = line.find_last_not_of(" \t\r");
    tokens->push_back(line.substr(a, b - a + 1));
  }
  if (tokens->empty()) {
    *error = "--auth-token-file: " + path + " holds no token";
    return false;
  }
  return true;
}

bool ReadableByOthers(const std::filesystem::path& path) {
  std::error_code ec;
  const auto mode = std::filesystem::status(path, ec).permissions();
  if (ec) return false;
  using std::filesystem::perms;
  return (mode & (perms::group_read | perms::others_read)) != perms::none;
}

bool IsLoopbackListenAddress(const std::string& address) {
  if (address.rfind("unix:", 0) == 0 || address.rfind("unix-abstract:", 0) == 0) return true;
  std::string host = address.substr(0, address.rfind(':'));
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

bool ReadPemFile(const std::string& flag, const std::filesystem::path& path, std::string* out,
                 std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = flag + ": cannot read " + path.string();
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(in), {});
  if (out->find("-----BEGIN") == std::string::npos) {
    *error = flag + ": " + path.string() + " is not a PEM file";
    return false;
  }
  return true;
}

}  // namespace wheelwear::server
