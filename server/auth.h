// Bearer tokens: the daemon's API tokens (--auth-token-file) and the per-job tokens of the
// workers an executor starts. Compared in constant time.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <grpcpp/server_context.h>

namespace wheelwear::server {

// The token of the call's "authorization: Bearer <token>" metadata (the scheme in any case), or "".
std::string BearerToken(const grpc::ServerContextBase& context);

// Equality whose time does not depend on where the strings differ.
bool SameToken(const std::string& a, const std::string& b);

// 128 random bits from the system's source, as 32 hex digits.
std::string NewToken();

// A token file: one token per line; blank lines and lines starting with # are skipped. False
// with one readable line when the file cannot be read or holds no token.
bool LoadTokenFile(const std::string& path, std::vector<std::string>* tokens, std::string* error);

// Whether users other than the owner may read the file (a token file should be 0600).
bool ReadableByOthers(const std::filesystem::path& path);

// Whether a --listen address reaches this machine only: a loopback host (127.0.0.0/8, ::1,
// localhost) or a Unix socket. Wildcards (0.0.0.0, [::], an empty host) and any other host are
// not.
bool IsLoopbackListenAddress(const std::string& address);

// A PEM file's text (certificates, keys); false with "FLAG: cannot read PATH" or "FLAG: PATH is
// not a PEM file".
bool ReadPemFile(const std::string& flag, const std::filesystem::path& path, std::string* out,
                 std::string* error);

}  // namespace wheelwear::server
