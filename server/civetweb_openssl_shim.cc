// A compatibility shim that lets Debian 12's civetweb (1.15) serve HTTPS with OpenSSL 3.
//
// That civetweb is built for the OpenSSL 1.1 API and loads OpenSSL at run time: it dlopen()s
// "libssl.so" and looks every function up by its 1.1 name. OpenSSL 3 renamed
// SSL_get_peer_certificate to SSL_get1_peer_certificate (the old name is only a macro now), so the
// lookup fails, civetweb keeps a null pointer and calls it on the first HTTPS connection: the
// process crashes.
//
// This library has the SONAME "libssl.so" and depends on the real libssl.so.3. Once it is loaded
// (civetweb_tls.cc does that before civetweb initialises TLS), the dynamic loader hands civetweb's
// dlopen("libssl.so") this library, and dlsym() finds every OpenSSL function through its dependency
// plus the old name here. SSL_get_peer_certificate always returned a new reference in 1.1, exactly
// as SSL_get1_peer_certificate does, so the forwarding is exact.
#include <openssl/ssl.h>

#undef SSL_get_peer_certificate

extern "C" {
__attribute__((visibility("default"))) X509* SSL_get_peer_certificate(const SSL* ssl);
X509* SSL_get_peer_certificate(const SSL* ssl) { return SSL_get1_peer_certificate(ssl); }
}
