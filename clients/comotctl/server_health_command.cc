// `comotctl server health`: the standard gRPC health check (grpc.health.v1.Health/Check) against
// comotd, for scripts and probes; exits 0 only when the server answers SERVING.
#include <memory>

#include "clients/comotctl/server_commands.h"
#include "clients/comotctl/server_health.grpc.pb.h"

namespace comot::cli {

void AddServerHealthCommand(CLI::App& server, const SessionPtr& session) {
  auto service = std::make_shared<std::string>();
  CLI::App* health = server.add_subcommand("health", "Ask the server whether it is serving (grpc.health.v1); exit 7 unless SERVING");
  health->add_option("--service", *service, "Check one service, e.g. comot.v1.LibraryService (default: the whole server)");
  health->callback([session, service] {
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(*service);
    const grpc::health::v1::HealthCheckResponse response =
        Call(*session, &grpc::health::v1::Health::Stub::Check, request);
    const std::string status = grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
    Print(*session, response, [&] {
      return session->options().address + (service->empty() ? "" : " " + *service) + ": " + status + "\n";
    });
    if (response.status() != grpc::health::v1::HealthCheckResponse::SERVING) {
      throw CommandError("server " + session->options().address + " is " + status, contract::exit_code::kUnavailable);
    }
  });
}

}  // namespace comot::cli
