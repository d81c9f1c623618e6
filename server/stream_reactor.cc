#include "server/stream_reactor.h"

#include <grpcpp/impl/codegen/proto_utils.h>

namespace comot::server {

bool ParseRaw(grpc::ByteBuffer& bytes, google::protobuf::Message* message) {
  grpc::ProtoBufferReader reader(&bytes);
  return reader.status().ok() && message->ParseFromZeroCopyStream(&reader);
}

grpc::ByteBuffer SerializeRaw(const google::protobuf::Message& message) {
  grpc::ByteBuffer bytes;
  bool own_buffer = false;
  // Serialising a message the server built cannot fail short of memory running out.
  (void)grpc::SerializationTraits<google::protobuf::Message>::Serialize(message, &bytes, &own_buffer);
  return bytes;
}

grpc::Status NotAValidMessage(const ApiMethod& method, int index, const google::protobuf::Message& message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                      "message " + std::to_string(index) + " of " + std::string(method.name) + " is not a valid " +
                          message.GetDescriptor()->full_name() + " (it does not parse as protobuf)");
}

}  // namespace comot::server
