#include "contract/client_channel.h"

#include <fstream>
#include <sstream>

#include "contract/token_file.h"

namespace comot::contract {
namespace {

Result<std::string> ReadCaFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InvalidArgument("cannot read TLS CA file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Result<ClientChannel> ClientChannel::Open(const ChannelOptions& options) {
  ClientChannel out;
  out.address_ = options.address;
  std::string token = options.token;
  if (!options.token_file.empty()) {
    Result<std::string> read = ReadTokenFile(options.token_file);
    if (!read.ok()) return read.status();
    token = std::move(*read);
  }
  if (!token.empty()) out.authorization_ = "Bearer " + token;
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (!options.tls_ca_file.empty()) {
    Result<std::string> ca = ReadCaFile(options.tls_ca_file);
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
