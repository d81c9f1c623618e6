#include "server/grpc_metrics_interceptor.h"

#include <chrono>
#include <string>

namespace comot::server {
namespace {

// Lives for one call: created when it starts, destroyed when it ends.
class MetricsInterceptor : public grpc::experimental::Interceptor {
 public:
  MetricsInterceptor(ServerMetrics* metrics, std::string method)
      : metrics_(metrics), method_(std::move(method)), start_(std::chrono::steady_clock::now()) {}

  // A call the client abandoned never sends a status; it still counts, as CANCELLED.
  ~MetricsInterceptor() override {
    if (!recorded_) Record(grpc::StatusCode::CANCELLED);
  }

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(grpc::experimental::InterceptionHookPoints::PRE_SEND_STATUS)) {
      Record(methods->GetSendStatus().error_code());
    }
    methods->Proceed();
  }

 private:
  void Record(grpc::StatusCode code) {
    recorded_ = true;
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
    metrics_->RecordRequest(Transport::kGrpc, method_, code, elapsed.count());
  }

  ServerMetrics* metrics_;
  std::string method_;
  std::chrono::steady_clock::time_point start_;
  bool recorded_ = false;
};

}  // namespace

grpc::experimental::Interceptor* MetricsInterceptorFactory::CreateServerInterceptor(
    grpc::experimental::ServerRpcInfo* info) {
  // gRPC names methods "/package.Service/Method"; the label drops the leading slash so it reads
  // like the HTTP routes' names.
  std::string method = info->method() == nullptr ? "" : info->method();
  if (!method.empty() && method.front() == '/') method.erase(0, 1);
  return new MetricsInterceptor(metrics_, std::move(method));
}

}  // namespace comot::server
