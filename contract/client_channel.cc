#include "contract/client_channel.h"

#include <fstream>
#include <sstream>

namespace comot::contract {
namespace {

Result<std::string> ReadWhole(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InvalidArgument(what + " " + path + " cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Trimmed(const std::string& text) {
  const char* blank = " \t\r\n";
  const size_t first = text.find_first_not_of(blank);
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(blank) - first + 1);
}

}  // namespace

Result<ClientChannel> ClientChannel::Open(const ChannelOptions& options) {
  ClientChannel out;
  out.address_ = options.address;
  std::string token = options.token;
  if (!options.token_file.empty()) {
    Result<std::string> read = ReadWhole(options.token_file, "token file");
    if (!read.ok()) return read.status();
    token = Trimmed(*read);
    if (token.empty()) return Status::InvalidArgument("token file " + options.token_file + " is empty");
  }
  if (!token.empty()) out.authorization_ = "Bearer " + token;
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (!options.tls_ca_file.empty()) {
    Result<std::string> ca = ReadWhole(options.tls_ca_file, "TLS CA file");
    if (!ca.ok()) return ca.status();
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = *ca;
    credentials = grpc::SslCredentials(ssl);
  }
  out.channel_ = grpc::CreateChannel(options.address, credentials);
  return out;
}

void ClientChannel::Authorize(grpc::ClientContext& context) const {
  if (!authorization_.empty()) context.AddMetadata("authorization", authorization_);
}

}  // namespace comot::contract
