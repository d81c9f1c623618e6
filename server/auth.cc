#include "server/auth.h"

#include <sys/stat.h>

#include <cctype>
#include <cstdlib>
#include <optional>

#include <spdlog/spdlog.h>

#include "contract/token_file.h"

namespace comot::server {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool StartsWithIgnoringCase(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (size_t i = 0; i < prefix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(s[i])) != std::tolower(static_cast<unsigned char>(prefix[i]))) {
      return false;
    }
  }
  return true;
}

grpc::Status Unauthenticated(std::string message) {
  return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, std::move(message));
}

// The token of an "authorization: Bearer <token>" value, or none for another form.
std::optional<std::string_view> BearerToken(std::string_view authorization) {
  constexpr std::string_view kScheme = "bearer ";
  if (!StartsWithIgnoringCase(authorization, kScheme)) return std::nullopt;
  return Trim(authorization.substr(kScheme.size()));
}

}  // namespace

Result<Authenticator> Authenticator::Load(const std::string& token_file, bool allow_anonymous_reads) {
  if (token_file.empty()) {
    const char* env = std::getenv("COMOT_TOKEN");
    return Authenticator(env == nullptr ? "" : std::string(Trim(env)), allow_anonymous_reads);
  }
  Result<std::string> token = contract::ReadTokenFile(token_file);
  if (!token.ok()) return token.status();
  struct stat info {};
  if (::stat(token_file.c_str(), &info) == 0 && (info.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    spdlog::warn("token file {} is accessible to other users; chmod 600 it", token_file);
  }
  return Authenticator(std::move(*token), allow_anonymous_reads);
}

grpc::Status Authenticator::Check(Access access, std::string_view authorization, const Caller& caller) const {
  grpc::Status status = Verify(access, authorization);
  if (!status.ok()) {
    spdlog::info("refused {} from {}: {}", caller.method.empty() ? "a call" : caller.method,
                 caller.peer.empty() ? "an unknown peer" : caller.peer, status.error_message());
  }
  return status;
}

grpc::Status Authenticator::Verify(Access access, std::string_view authorization) const {
  if (access == Access::kOpen || (access == Access::kRead && allow_anonymous_reads_)) {
    return grpc::Status::OK;
  }
  const std::string need =
      access == Access::kMutate
          ? "this call changes server state and needs a bearer token"
          : "this server needs a bearer token for reads too (it runs without --allow-anonymous-reads)";
  if (!has_token()) {
    return Unauthenticated(need + ", but none is configured on the server (start it with --token-file "
                                  "or COMOT_TOKEN)");
  }
  if (Trim(authorization).empty()) {
    return Unauthenticated(need + ": send the header 'authorization: Bearer <token>'");
  }
  const std::optional<std::string_view> presented = BearerToken(authorization);
  if (!presented) return Unauthenticated("the authorization header must have the form 'Bearer <token>'");
  if (!ConstantTimeEquals(*presented, token_)) {
    return Unauthenticated("invalid bearer token");
  }
  return grpc::Status::OK;
}

namespace {

std::string_view AuthorizationOf(const grpc::ServerContextBase& context) {
  const auto& metadata = context.client_metadata();
  const auto it = metadata.find("authorization");
  return it == metadata.end() ? std::string_view() : std::string_view(it->second.data(), it->second.size());
}

}  // namespace

grpc::Status Authenticator::Check(Access access, const grpc::ServerContextBase& context,
                                  std::string_view method) const {
  const std::string peer = context.peer();
  return Check(access, AuthorizationOf(context), Caller{method, peer});
}

bool Authenticator::PresentsToken(const grpc::ServerContextBase& context) const {
  const std::optional<std::string_view> presented = BearerToken(AuthorizationOf(context));
  return has_token() && presented && ConstantTimeEquals(*presented, token_);
}

bool ConstantTimeEquals(std::string_view a, std::string_view b) {
  // Walks all of b whatever a holds; the lengths enter the result, not the control flow.
  unsigned char difference = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < b.size(); ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    difference |= static_cast<unsigned char>(x ^ static_cast<unsigned char>(b[i]));
  }
  return difference == 0;
}

}  // namespace comot::server
