#include "clients/comotctl/server_call.h"

#include <iostream>

#include "contract/proto_json.h"

namespace comot::cli {

const ServerConnection& ServerSession::connection() {
  if (!connection_) connection_.emplace(options_);
  return *connection_;
}

std::string MessageJson(const google::protobuf::Message& message) {
  std::string json;
  const grpc::Status status = contract::ToJson(message, &json);
  if (!status.ok()) throw CommandError(status.error_message());
  return json;
}

void Print(const ServerSession& session, const google::protobuf::Message& message,
           const std::function<std::string()>& render) {
  std::cout << (session.json() ? MessageJson(message) + "\n" : render()) << std::flush;
}

}  // namespace comot::cli
