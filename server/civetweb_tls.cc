#include "server/civetweb_tls.h"

#include <dlfcn.h>
#include <openssl/err.h>
#include <openssl/ssl.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

namespace comot::server {
namespace {

constexpr const char* kShimFileName = "libcomot_civetweb_openssl.so";

// The first OpenSSL error queued on this thread, or "unknown reason".
std::string OpenSslError() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "unknown reason";
  char text[256];
  ERR_error_string_n(code, text, sizeof(text));
  return text;
}

Status LoadShim() {
  std::vector<std::string> candidates;
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) candidates.push_back((executable.parent_path() / kShimFileName).string());
  candidates.push_back(COMOT_CIVETWEB_OPENSSL_SHIM);
  std::string tried;
  for (const std::string& path : candidates) {
    // Never closed: civetweb's handle to "libssl.so" is this library from now on.
    if (dlopen(path.c_str(), RTLD_NOW) != nullptr) return Status::Ok();
    tried += (tried.empty() ? "" : "; ") + std::string(dlerror());
  }
  return Status::FailedPrecondition("HTTPS needs " + std::string(kShimFileName) +
                                    " (built with comotd) to make civetweb work with OpenSSL 3: " + tried);
}

}  // namespace

Status PrepareCivetwebOpenSsl() {
  static std::once_flag once;
  static Status status;
  std::call_once(once, [] { status = LoadShim(); });
  return status;
}

Status ConfigureTlsContext(void* ssl_ctx, const std::string& cert_file, const std::string& key_file) {
  auto* context = static_cast<SSL_CTX*>(ssl_ctx);
  if (SSL_CTX_set_min_proto_version(context, TLS1_2_VERSION) != 1) {
    return Status::Internal("cannot require TLS 1.2: " + OpenSslError());
  }
  if (SSL_CTX_use_certificate_chain_file(context, cert_file.c_str()) != 1) {
    return Status::InvalidArgument("TLS certificate " + cert_file + ": " + OpenSslError());
  }
  if (SSL_CTX_use_PrivateKey_file(context, key_file.c_str(), SSL_FILETYPE_PEM) != 1) {
    return Status::InvalidArgument("TLS key " + key_file + ": " + OpenSslError());
  }
  if (SSL_CTX_check_private_key(context) != 1) {
    return Status::InvalidArgument("TLS key " + key_file + " does not belong to certificate " + cert_file);
  }
  return Status::Ok();
}

Status CheckTlsFiles(const std::string& cert_file, const std::string& key_file) {
  std::unique_ptr<SSL_CTX, decltype(&SSL_CTX_free)> context(SSL_CTX_new(TLS_server_method()), &SSL_CTX_free);
  if (context == nullptr) return Status::Internal("cannot create an OpenSSL context: " + OpenSslError());
  return ConfigureTlsContext(context.get(), cert_file, key_file);
}

}  // namespace comot::server
