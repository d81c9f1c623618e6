// A minimal Sphero gateway for tests/cli/comotctl_server_test.sh, so that growth jobs exist to
// watch and cancel (the real gateway programs come later): it Connects, registers the simulated
// three-robot Sphero swarm, and answers every RunJob by running the configuration on SpheroSwarm and
// streaming its windows, each after `window_ms` of wall time so a job lasts long enough to cancel.
// Runs until the server ends the stream or the process is killed.
//   server_test_gateway HOST:PORT TOKEN_FILE GATEWAY_ID WINDOW_MS
#include <chrono>
#include <iostream>
#include <thread>

#include "clients/comotctl/server_connection.h"
#include "clients/comotctl/server_values.h"
#include "comot/v1/gateway.grpc.pb.h"
#include "contract/types_conversion.h"
#include "robot_gateways/sphero/sphero_swarm.h"

namespace comot::cli {
namespace {

using Stream = grpc::ClientReaderWriter<v1::GatewayMessage, v1::ServerMessage>;

// Runs one job to the end and reports it; the windows continue the gateway's sequence numbers.
bool Run(Stream& stream, const v1::RunJob& job, const std::string& gateway_id, uint64_t& next_sequence,
         std::chrono::milliseconds window_wall_time) {
  SpheroSwarm swarm;
  swarm.Reset(job.seed());
  const int ticks = static_cast<int>(job.seconds() / swarm.description().tick_seconds + 0.5);
  const std::vector<TrajectoryFrame> frames = swarm.Run(Require(contract::ParamsFromProto(job.params(), "params"), "run job"), ticks).frames;
  const size_t window_ticks = job.window_ticks() > 0 ? job.window_ticks() : 10;
  v1::GatewayMessage result;
  v1::RunResult& run = *result.mutable_run_result();
  run.set_run_id(job.run_id());
  run.set_first_sequence(next_sequence);
  for (size_t start = 0; start < frames.size(); start += window_ticks) {
    std::this_thread::sleep_for(window_wall_time);
    v1::GatewayMessage message;
    v1::TelemetryWindow& window = *message.mutable_window();
    window.set_gateway_id(gateway_id);
    window.set_sequence(next_sequence++);
    window.set_platform(swarm.description().name);
    window.set_behaviour_id(job.behaviour_id());  // the server stored the run's behaviour before sending it
    for (size_t f = start; f < std::min(frames.size(), start + window_ticks); ++f) contract::ToProto(frames[f], window.add_frames());
    if (!stream.Write(message)) return false;
  }
  run.set_last_sequence(next_sequence - 1);
  run.set_outcome(v1::RunResult::COMPLETED);
  run.set_seconds(job.seconds());
  return stream.Write(result);
}

int Serve(const std::string& address, const std::string& token_file, const std::string& gateway_id,
          std::chrono::milliseconds window_wall_time) {
  ConnectionOptions options;
  options.address = address;
  options.token_file = token_file;
  options.stream_timeout_seconds = 0;
  const ServerConnection connection(options);
  v1::GatewayService::Stub stub(connection.channel());
  grpc::ClientContext context;
  connection.Prepare(context, CallLength::kStream);
  std::unique_ptr<Stream> stream = stub.Connect(&context);

  const PlatformDescription platform = SpheroSwarm().description();
  v1::GatewayMessage hello;
  v1::Register& registration = *hello.mutable_register_();
  registration.set_gateway_id(gateway_id);
  registration.set_platform(platform.name);
  registration.set_robots(static_cast<uint32_t>(platform.agent_count));
  registration.set_arena_width(platform.arena_width);
  registration.set_arena_height(platform.arena_height);
  registration.set_software("comotctl server_test_gateway");
  v1::ServerMessage message;
  if (!stream->Write(hello) || !stream->Read(&message) || !message.has_registered()) {
    std::cerr << "server_test_gateway: registration failed: " << stream->Finish().error_message() << "\n";
    return 1;
  }
  uint64_t next_sequence = message.registered().last_acknowledged_sequence() + 1;
  std::cout << "registered " << gateway_id << " for " << platform.name << std::endl;
  // Runs are short and run inside this loop, so a CancelRun is read only after its run has ended
  // with a RunResult, which the server no longer waits for; it needs no answer.
  while (stream->Read(&message)) {
    if (message.has_ack() && message.ack().result() == v1::WindowAck::REJECTED) {
      std::cout << "window " << message.ack().sequence() << " rejected: " << message.ack().message() << std::endl;
    }
    if (message.has_run_job() && !Run(*stream, message.run_job(), gateway_id, next_sequence, window_wall_time)) break;
  }
  const grpc::Status status = stream->Finish();
  std::cout << "stream ended: " << status.error_message() << std::endl;
  return status.ok() ? 0 : 1;
}

}  // namespace
}  // namespace comot::cli

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: server_test_gateway HOST:PORT TOKEN_FILE GATEWAY_ID WINDOW_MS\n";
    return 2;
  }
  try {
    return comot::cli::Serve(argv[1], argv[2], argv[3], std::chrono::milliseconds(std::stoi(argv[4])));
  } catch (const comot::cli::CommandError& e) {
    std::cerr << "server_test_gateway: " << e.what() << "\n";
    return 1;
  }
}
