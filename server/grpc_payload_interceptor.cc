#include "server/grpc_payload_interceptor.h"

#include <string>

namespace comot::server {
namespace {

using grpc::experimental::InterceptionHookPoints;

class PayloadInterceptor : public grpc::experimental::Interceptor {
 public:
  explicit PayloadInterceptor(std::string method) : method_(std::move(method)) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    // A unary request that arrived but did not parse leaves no message behind.
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_MESSAGE) &&
        methods->GetRecvMessage() == nullptr) {
      unparsable_ = true;
    }
    if (unparsable_ && methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS) &&
        methods->GetSendStatus().error_code() == grpc::StatusCode::INTERNAL) {
      methods->ModifySendStatus(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                             "the request is not a valid protobuf message for " + method_));
    }
    methods->Proceed();
  }

 private:
  std::string method_;
  bool unparsable_ = false;
};

}  // namespace

grpc::experimental::Interceptor* PayloadInterceptorFactory::CreateServerInterceptor(
    grpc::experimental::ServerRpcInfo* info) {
  if (info->type() != grpc::experimental::ServerRpcInfo::Type::UNARY) return nullptr;
  std::string method = info->method() == nullptr ? "" : info->method();
  if (!method.empty() && method.front() == '/') method.erase(0, 1);
  return new PayloadInterceptor(std::move(method));
}

}  // namespace comot::server
