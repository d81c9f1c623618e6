// HTTPS for the civetweb front end: making civetweb's run-time OpenSSL loading work (see
// civetweb_openssl_shim.cc) and putting comotd's certificate and key into civetweb's SSL_CTX.
#pragma once

#include <string>

#include "engine/common/status.h"

namespace comot::server {

// Loads the shim so that civetweb's TLS initialisation (mg_init_library with MG_FEATURES_TLS) can
// succeed; call it before that. Looks next to the running executable first, then where the build
// put it. Idempotent and thread-safe.
Status PrepareCivetwebOpenSsl();

// Configures `ssl_ctx` (an SSL_CTX* that civetweb created) to present the PEM certificate chain in
// `cert_file` with the private key in `key_file`, TLS 1.2 or newer. The error names the file and
// OpenSSL's reason.
Status ConfigureTlsContext(void* ssl_ctx, const std::string& cert_file, const std::string& key_file);

// The same checks on a context of its own, for a front end whose TLS library reports a bad file
// only as a failure to start (gRPC's BuildAndStart returns null, as for an address in use).
Status CheckTlsFiles(const std::string& cert_file, const std::string& key_file);

}  // namespace comot::server
