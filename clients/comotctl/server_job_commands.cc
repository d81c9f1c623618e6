// `comotctl server jobs list|show|watch|cancel`: JobService — the server's long-running work
// (library growth and background rebuilds).
#include <cmath>
#include <iostream>
#include <map>
#include <memory>

#include "clients/comotctl/server_commands.h"
#include "clients/comotctl/server_values.h"
#include "comot/v1/jobs.grpc.pb.h"

namespace comot::cli {
namespace {

using Stub = v1::JobService::Stub;

std::string Percent(double fraction) { return Fixed(100.0 * fraction, 0) + " %"; }

std::string JobDetails(const v1::Job& job) {
  std::string out = "job " + job.id() + ": " + JobKindName(job.kind()) + " on " + job.platform() + ", " +
                    JobStateName(job.state()) + " " + Percent(job.progress()) +
                    (job.message().empty() ? "" : ": " + job.message()) + "\ncreated " +
                    FormatTimestamp(job.created_at()) + ", updated " + FormatTimestamp(job.updated_at()) + "\n";
  if (job.has_result()) {
    const v1::JobResult& r = job.result();
    out += "result: library version " + (r.has_library_version() ? std::to_string(r.library_version()) : "none") +
           ", " + std::to_string(r.steps()) + " steps, behaviours " + FormatCounts(r.counts()) + "\n";
  }
  return out;
}

std::string JobsTable(const v1::ListJobsResponse& response) {
  Table table({"id", "kind", "platform", "state", "progress", "updated", "message"});
  for (const v1::Job& job : response.jobs()) {
    table.Add({job.id(), JobKindName(job.kind()), job.platform(), JobStateName(job.state()), Percent(job.progress()),
               FormatTimestamp(job.updated_at()), job.message()});
  }
  return table.Render();
}

bool Finished(v1::Job::State state) {
  return state == v1::Job::SUCCEEDED || state == v1::Job::FAILED || state == v1::Job::CANCELLED ||
         state == v1::Job::INTERRUPTED;
}

// Registers `name ID` whose callback runs `action` on the id.
void AddJobIdCommand(CLI::App* jobs, const std::string& name, const std::string& description,
                     std::function<void(const std::string&)> action) {
  auto id = std::make_shared<std::string>();
  CLI::App* command = jobs->add_subcommand(name, description);
  command->add_option("job", *id, "Job id")->required();
  command->callback([id, action = std::move(action)] { action(*id); });
}

}  // namespace

void WatchJob(ServerSession& session, const std::string& job_id) {
  Stub stub(session.connection().channel());
  grpc::ClientContext context;
  session.connection().Prepare(context, CallLength::kStream);
  v1::WatchJobRequest request;
  request.set_job_id(job_id);
  std::unique_ptr<grpc::ClientReader<v1::Job>> reader = stub.WatchJob(&context, request);
  ProgressBar bar("job " + job_id, "%");
  v1::Job job;
  bool seen = false;
  for (v1::Job update; reader->Read(&update); seen = true) {
    job = update;
    if (session.json()) {
      std::cout << MessageJson(job) << "\n" << std::flush;
    } else {
      bar.Update(std::llround(100.0 * job.progress()), 100, JobStateName(job.state()) + " " + job.message());
    }
  }
  bar.Finish();
  const grpc::Status status = reader->Finish();
  if (!status.ok()) throw ServerError(status);
  if (!seen || !Finished(job.state())) {
    throw CommandError("the watch of job " + job_id + " ended before the job did" +
                           (seen ? " (last state " + JobStateName(job.state()) + ")" : ""),
                       contract::exit_code::kUnavailable);
  }
  if (!session.json()) std::cout << JobDetails(job);
  if (job.state() == v1::Job::FAILED) {
    throw CommandError("job " + job_id + " failed: " + job.message(), server_exit::kJobFailed);
  }
  if (job.state() == v1::Job::CANCELLED) throw CommandError("job " + job_id + " was cancelled", server_exit::kJobCancelled);
  if (job.state() == v1::Job::INTERRUPTED) {
    throw CommandError("job " + job_id + " was interrupted: " + job.message(), server_exit::kJobInterrupted);
  }
}

void AddServerJobCommands(CLI::App& server, const SessionPtr& session) {
  CLI::App* jobs = server.add_subcommand("jobs", "The server's long-running jobs (library growth, rebuilds)");
  jobs->require_subcommand(1);

  struct ListOptions {
    std::string platform;
    v1::Job::State state = v1::Job::STATE_UNSPECIFIED;
  };
  auto o = std::make_shared<ListOptions>();
  CLI::App* list = jobs->add_subcommand("list", "Jobs, newest first");
  list->add_option("--platform", o->platform, "Only this platform's jobs");
  CLI::Option* state = list->add_option("--state", o->state, "Only jobs in this state")
      ->transform(CLI::CheckedTransformer(std::map<std::string, v1::Job::State>{{"queued", v1::Job::QUEUED},
                                                                                {"running", v1::Job::RUNNING},
                                                                                {"succeeded", v1::Job::SUCCEEDED},
                                                                                {"failed", v1::Job::FAILED},
                                                                                {"cancelled", v1::Job::CANCELLED},
                                                                                {"interrupted", v1::Job::INTERRUPTED}}))
      ->option_text("queued|running|succeeded|failed|cancelled|interrupted");
  list->callback([session, o, state] {
    v1::ListJobsRequest request;
    request.set_platform(o->platform);
    if (state->count() > 0) request.set_state(o->state);
    const v1::ListJobsResponse response = CallAllPages(*session, &Stub::ListJobs, request);
    Print(*session, response, [&] { return JobsTable(response); });
  });

  AddJobIdCommand(jobs, "show", "One job: state, progress, message, result", [session](const std::string& id) {
    v1::GetJobRequest request;
    request.set_job_id(id);
    CallAndPrint(*session, &Stub::GetJob, request, JobDetails);
  });
  AddJobIdCommand(jobs, "watch",
                  "Follow a job with a progress bar until it ends; exit 0 when it SUCCEEDED, 9 FAILED, 10 CANCELLED",
                  [session](const std::string& id) { WatchJob(*session, id); });
  AddJobIdCommand(jobs, "cancel", "Ask a job to stop (it becomes CANCELLED once its current step ends)",
                  [session](const std::string& id) {
                    v1::CancelJobRequest request;
                    request.set_job_id(id);
                    CallAndPrint(*session, &Stub::CancelJob, request, JobDetails);
                  });
}

}  // namespace comot::cli
