#include "server/test_http_client.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <openssl/err.h>
#include <openssl/ssl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <memory>

namespace comot::server::testing {
namespace {

// The socket, optionally wrapped in TLS; closes both on destruction.
class Connection {
 public:
  ~Connection() {
    if (ssl_ != nullptr) SSL_free(ssl_);
    if (ssl_ctx_ != nullptr) SSL_CTX_free(ssl_ctx_);
    if (fd_ >= 0) ::close(fd_);
  }

  Status Open(int port, const std::string& ca_file) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) return Status::Internal("socket() failed");
    const timeval timeout{5, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
    ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof(timeout));
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
      return Status::Internal("cannot connect to 127.0.0.1:" + std::to_string(port));
    }
    if (ca_file.empty()) return Status::Ok();
    ssl_ctx_ = SSL_CTX_new(TLS_client_method());
    if (ssl_ctx_ == nullptr || SSL_CTX_load_verify_locations(ssl_ctx_, ca_file.c_str(), nullptr) != 1) {
      return Status::Internal("cannot load CA file " + ca_file);
    }
    SSL_CTX_set_verify(ssl_ctx_, SSL_VERIFY_PEER, nullptr);
    ssl_ = SSL_new(ssl_ctx_);
    SSL_set_fd(ssl_, fd_);
    SSL_set_tlsext_host_name(ssl_, "localhost");
    SSL_set1_host(ssl_, "localhost");
    if (SSL_connect(ssl_) != 1) {
      char reason[256];
      ERR_error_string_n(ERR_get_error(), reason, sizeof(reason));
      return Status::Internal(std::string("TLS handshake failed: ") + reason);
    }
    return Status::Ok();
  }

  bool WriteAll(std::string_view data) {
    while (!data.empty()) {
      const long n = ssl_ != nullptr ? SSL_write(ssl_, data.data(), static_cast<int>(data.size()))
                                     : ::send(fd_, data.data(), data.size(), MSG_NOSIGNAL);
      if (n <= 0) return false;
      data.remove_prefix(static_cast<size_t>(n));
    }
    return true;
  }

  std::string ReadToEnd() {
    std::string data;
    char buffer[16 * 1024];
    while (true) {
      const long n = ssl_ != nullptr ? SSL_read(ssl_, buffer, sizeof(buffer)) : ::recv(fd_, buffer, sizeof(buffer), 0);
      if (n <= 0) return data;
      data.append(buffer, static_cast<size_t>(n));
    }
  }

 private:
  int fd_ = -1;
  SSL_CTX* ssl_ctx_ = nullptr;
  SSL* ssl_ = nullptr;
};

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

Result<TestHttpResponse> Parse(const std::string& raw) {
  const size_t header_end = raw.find("\r\n\r\n");
  if (header_end == std::string::npos || raw.compare(0, 9, "HTTP/1.1 ") != 0) {
    return Status::Internal("not an HTTP/1.1 response: '" + raw.substr(0, 80) + "'");
  }
  TestHttpResponse response;
  response.status = std::stoi(raw.substr(9, 3));
  size_t line = raw.find("\r\n") + 2;
  while (line < header_end) {
    const size_t end = raw.find("\r\n", line);
    const std::string header = raw.substr(line, end - line);
    const size_t colon = header.find(':');
    if (colon != std::string::npos) {
      const size_t value = header.find_first_not_of(' ', colon + 1);
      response.headers[Lower(header.substr(0, colon))] = value == std::string::npos ? "" : header.substr(value);
    }
    line = end + 2;
  }
  response.body = raw.substr(header_end + 4);
  if (const auto length = response.headers.find("content-length"); length != response.headers.end()) {
    response.body.resize(std::min(response.body.size(), static_cast<size_t>(std::stoul(length->second))));
  }
  return response;
}

}  // namespace

Result<TestHttpResponse> HttpCall(int port, const TestHttpRequest& request) {
  Connection connection;
  if (Status opened = connection.Open(port, request.tls_ca_file); !opened.ok()) return opened;
  std::string raw = request.method + " " + request.target + " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n";
  raw += "Content-Length: " + std::to_string(request.body.size()) + "\r\n";
  for (const auto& [name, value] : request.headers) raw += name + ": " + value + "\r\n";
  raw += "\r\n" + request.body;
  if (!connection.WriteAll(raw)) return Status::Internal("cannot send the request");
  return Parse(connection.ReadToEnd());
}

}  // namespace comot::server::testing
