// `comotctl server telemetry upload`: a recorded trajectory into the server as telemetry windows on
// one TelemetryService.Upload stream; prints what the server made of them.
#include <memory>

#include "clients/comotctl/server_commands.h"
#include "clients/comotctl/server_telemetry.h"
#include "clients/comotctl/server_values.h"
#include "comot/v1/telemetry.grpc.pb.h"

namespace comot::cli {
namespace {

std::string UploadReport(const UploadOptions& o, const std::vector<v1::Frame>& frames,
                         const std::vector<v1::TelemetryWindow>& windows, const v1::UploadSummary& summary) {
  std::string out = o.csv_path + ": " + std::to_string(frames.size()) + " frames of " +
                    std::to_string(frames.front().robots_size()) + " robots in " + std::to_string(windows.size()) +
                    " windows (up to " + std::to_string(o.window_frames) + " frames), gateway " + o.gateway_id +
                    ", sequences " + std::to_string(windows.front().sequence()) + "-" +
                    std::to_string(windows.back().sequence()) + "\n\n";
  Table table({"accepted", "duplicates", "rejected", "last acknowledged sequence"});
  table.Add({std::to_string(summary.accepted()), std::to_string(summary.duplicates()),
             std::to_string(summary.rejected()), std::to_string(summary.last_acknowledged_sequence())});
  out += table.Render();
  for (const v1::WindowAck& ack : summary.acks()) {
    if (ack.result() == v1::WindowAck::REJECTED) {
      out += "sequence " + std::to_string(ack.sequence()) + " rejected: " + ack.message() + "\n";
    }
  }
  if (summary.rejected() > 0 && summary.last_acknowledged_sequence() >= o.first_sequence) {
    out += "(if these sequences hold another recording of gateway " + o.gateway_id + ", upload this one with " +
           "--first-sequence " + std::to_string(summary.last_acknowledged_sequence() + 1) + " or another --gateway-id)\n";
  }
  return out;
}

void Upload(ServerSession& session, const UploadOptions& o) {
  const std::vector<v1::Frame> frames = Require(ParseTrajectoryCsv(ReadFile(o.csv_path)), o.csv_path);
  const ResolvedConfiguration configuration = ResolveConfiguration(session, o.platform, o.configuration);
  v1::TelemetryWindow header;
  header.set_gateway_id(o.gateway_id);
  header.set_platform(o.platform);
  if (configuration.behaviour_id) {
    header.set_behaviour_id(*configuration.behaviour_id);
  } else {
    *header.mutable_params() = configuration.params;
  }
  if (o.label != v1::LABEL_UNLABELLED) header.set_label(o.label);
  const std::vector<v1::TelemetryWindow> windows = SplitIntoWindows(header, frames, o.window_frames, o.first_sequence);

  v1::TelemetryService::Stub stub(session.connection().channel());
  grpc::ClientContext context;
  session.connection().Prepare(context, CallLength::kStream);
  v1::UploadSummary summary;
  std::unique_ptr<grpc::ClientWriter<v1::TelemetryWindow>> writer = stub.Upload(&context, &summary);
  for (const v1::TelemetryWindow& window : windows) {
    if (!writer->Write(window)) break;  // the server ended the stream; Finish says why
  }
  writer->WritesDone();
  const grpc::Status status = writer->Finish();
  if (!status.ok()) throw ServerError(status);
  Print(session, summary, [&] { return UploadReport(o, frames, windows, summary); });
  if (summary.rejected() > 0) {
    throw CommandError("the server rejected " + std::to_string(summary.rejected()) + " of " +
                           std::to_string(windows.size()) + " windows",
                       contract::exit_code::kInvalidArgument);
  }
}

}  // namespace

void AddServerTelemetryCommands(CLI::App& server, const SessionPtr& session) {
  CLI::App* telemetry = server.add_subcommand("telemetry", "Robot recordings into the server");
  telemetry->require_subcommand(1);
  auto o = std::make_shared<UploadOptions>();
  CLI::App* upload = telemetry->add_subcommand(
      "upload",
      "Upload a trajectory CSV (as `comotctl platform run` writes) as telemetry windows; idempotent: uploading "
      "the same file with the same gateway id again reports duplicates");
  AddUploadOptions(upload, *o);
  upload->callback([session, o] { Upload(*session, *o); });
}

}  // namespace comot::cli
