#include "robot_gateways/gateway/gateway_runtime.h"

#include <algorithm>
#include <random>
#include <thread>

#include <spdlog/spdlog.h>

#include "contract/status_codes.h"
#include "contract/types_conversion.h"

namespace comot::gateway {
namespace {

// Windows sent per look at the spool: bounds the copy while the send loop stays responsive.
constexpr std::size_t kSendBatch = 256;
// How often the send loop looks for work it was not woken for (a lost notification costs this).
constexpr std::chrono::milliseconds kSendPoll(100);
// How long a stopping gateway waits for the acknowledgements of what it has sent.
constexpr std::chrono::seconds kDrainTime(2);

// Refusals a retry cannot fix: the server does not know the platform, the robots do not match it,
// or the token is wrong. Everything else (UNAVAILABLE, a dropped stream) is worth reconnecting for.
bool Fatal(grpc::StatusCode code) {
  return code == grpc::StatusCode::NOT_FOUND || code == grpc::StatusCode::INVALID_ARGUMENT ||
         code == grpc::StatusCode::UNAUTHENTICATED || code == grpc::StatusCode::PERMISSION_DENIED;
}

}  // namespace

GatewayRuntime::GatewayRuntime(SwarmPlatform& swarm, contract::ClientChannel channel, WindowSpool& spool,
                               GatewayOptions options)
    : swarm_(swarm), channel_(std::move(channel)), spool_(spool), options_(std::move(options)) {}

GatewayRuntime::~GatewayRuntime() { Stop(); }

void GatewayRuntime::Stop() {
  std::lock_guard lock(mutex_);
  stopping_ = true;
  // A registered connection drains first (ServeConnection); one still connecting is abandoned.
  if (live_context_ && !connected_) live_context_->TryCancel();
  changed_.notify_all();
}

GatewaySummary GatewayRuntime::Progress() {
  std::lock_guard lock(mutex_);
  return summary_;
}

grpc::Status GatewayRuntime::Serve(GatewaySummary* summary) {
  std::thread runner([this] { RunJobs(); });
  // A drain blocked in Write (a server that stopped reading) must not hold the stop forever.
  std::thread watchdog([this] {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return stopping_; });
    if (changed_.wait_for(lock, kDrainTime + std::chrono::milliseconds(500), [this] { return served_; })) return;
    if (live_context_) live_context_->TryCancel();
  });
  std::mt19937_64 jitter(options_.jitter_seed);
  std::chrono::milliseconds backoff = options_.first_backoff;
  grpc::Status outcome = grpc::Status::OK;
  while (true) {
    const int registered_before = Progress().connections;
    std::optional<grpc::Status> refusal;
    ServeConnection(&refusal);
    if (refusal) {
      outcome = *refusal;
      Stop();
      break;
    }
    std::unique_lock lock(mutex_);
    if (stopping_) break;
    if (summary_.connections > registered_before) backoff = options_.first_backoff;
    // Jitter in [backoff/2, backoff]: gateways that lost the same server do not return in step.
    std::uniform_int_distribution<long> spread(backoff.count() / 2, backoff.count());
    const std::chrono::milliseconds delay(spread(jitter));
    changed_.wait_for(lock, delay, [this] { return stopping_; });
    if (stopping_) break;
    backoff = std::min(options_.max_backoff, backoff * 2);
  }
  runner.join();
  {
    std::lock_guard lock(mutex_);
    served_ = true;
    changed_.notify_all();
  }
  watchdog.join();
  const std::size_t spooled = spool_.size();
  std::lock_guard lock(mutex_);
  summary_.spooled_at_exit = spooled;
  *summary = summary_;
  return outcome;
}

void GatewayRuntime::ServeConnection(std::optional<grpc::Status>* refusal) {
  grpc::ClientContext context;
  channel_.Authorize(context);
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    live_context_ = &context;
  }
  v1::GatewayService::Stub stub(channel_.channel());
  std::unique_ptr<Stream> stream = stub.Connect(&context);
  const PlatformDescription& platform = swarm_.description();
  v1::GatewayMessage hello;
  v1::Register& registration = *hello.mutable_register_();
  registration.set_gateway_id(options_.gateway_id);
  registration.set_platform(platform.name);
  registration.set_robots(static_cast<std::uint32_t>(platform.agent_count));
  registration.set_arena_width(platform.arena_width);
  registration.set_arena_height(platform.arena_height);
  registration.set_software(options_.software);

  v1::ServerMessage first;
  if (!stream->Write(hello) || !stream->Read(&first) || !first.has_registered()) {
    const grpc::Status status = stream->Finish();
    {
      std::lock_guard lock(mutex_);
      live_context_ = nullptr;
      if (stopping_) return;
    }
    if (Fatal(status.error_code())) {
      spdlog::error("gateway {}: {} refused the registration: {}: {}", options_.gateway_id, channel_.address(),
                    contract::StatusCodeName(status.error_code()), status.error_message());
      *refusal = status;
    } else {
      spdlog::warn("gateway {}: cannot reach {}: {}: {}", options_.gateway_id, channel_.address(),
                   contract::StatusCodeName(status.error_code()), status.error_message());
    }
    return;
  }
  const std::uint64_t held = first.registered().last_acknowledged_sequence();
  spool_.AcknowledgeThrough(held);
  {
    std::lock_guard lock(mutex_);
    connected_ = true;
    ++summary_.connections;
  }
  spdlog::info("gateway {}: registered {} ({} robots) with {}; the server holds up to window {}, {} to resend",
               options_.gateway_id, platform.name, platform.agent_count, channel_.address(), held, spool_.size());

  std::thread reader([this, &stream] { ReadMessages(*stream); });
  std::uint64_t sent_through = held;
  std::optional<std::chrono::steady_clock::time_point> drain_until;
  while (SendPending(*stream, &sent_through)) {
    if (drain_until && (spool_.size() == 0 || std::chrono::steady_clock::now() >= *drain_until)) break;
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, kSendPoll, [&] {
      return (stopping_ && !drain_until) || !connected_ || !results_.empty() || spool_.last_sequence() > sent_through;
    });
    if (!connected_) break;
    // Stopping: the run is cancelled; what was sent gets its acknowledgements, so a clean stop
    // leaves the spool empty (and a server that does not answer in time leaves it on disk).
    if (stopping_ && !drain_until) drain_until = std::chrono::steady_clock::now() + kDrainTime;
  }
  context.TryCancel();  // releases the reader
  reader.join();
  const grpc::Status ended = stream->Finish();
  ConnectionLost();
  bool stopping;
  {
    std::lock_guard lock(mutex_);
    live_context_ = nullptr;
    stopping = stopping_;
  }
  if (!stopping) {
    spdlog::warn("gateway {}: connection to {} ended ({}: {}); {} windows spooled", options_.gateway_id,
                 channel_.address(), contract::StatusCodeName(ended.error_code()), ended.error_message(),
                 spool_.size());
  }
}

bool GatewayRuntime::SendPending(Stream& stream, std::uint64_t* sent_through) {
  for (std::vector<v1::TelemetryWindow> batch; !(batch = spool_.After(*sent_through, kSendBatch)).empty();) {
    for (v1::TelemetryWindow& window : batch) {
      v1::GatewayMessage message;
      *message.mutable_window() = std::move(window);
      if (!stream.Write(message)) return false;
      *sent_through = message.window().sequence();
    }
    std::lock_guard lock(mutex_);
    summary_.windows_sent += batch.size();
  }
  // A run's result follows its last window, so the server has every window the result names.
  while (true) {
    v1::GatewayMessage result;
    {
      std::lock_guard lock(mutex_);
      if (results_.empty() || results_.front().run_result().last_sequence() > *sent_through) return true;
      result = std::move(results_.front());
      results_.pop_front();
    }
    if (!stream.Write(result)) return false;
  }
}

void GatewayRuntime::ReadMessages(Stream& stream) {
  for (v1::ServerMessage message; stream.Read(&message);) {
    if (message.has_ack()) {
      const v1::WindowAck& ack = message.ack();
      spool_.Acknowledge(ack.sequence());
      std::lock_guard lock(mutex_);
      if (ack.result() == v1::WindowAck::ACCEPTED) ++summary_.acks_accepted;
      if (ack.result() == v1::WindowAck::DUPLICATE) ++summary_.acks_duplicate;
      if (ack.result() == v1::WindowAck::REJECTED) {
        ++summary_.acks_rejected;
        spdlog::warn("gateway {}: window {} rejected: {}", options_.gateway_id, ack.sequence(), ack.message());
      }
    } else if (message.has_run_job()) {
      std::lock_guard lock(mutex_);
      jobs_.push_back(message.run_job());
      changed_.notify_all();
    } else if (message.has_cancel_run()) {
      const std::string& run_id = message.cancel_run().run_id();
      std::lock_guard lock(mutex_);
      if (current_run_ == run_id) cancel_current_ = true;
      std::erase_if(jobs_, [&](const v1::RunJob& job) { return job.run_id() == run_id; });
      changed_.notify_all();
    }
  }
  std::lock_guard lock(mutex_);
  connected_ = false;
  changed_.notify_all();
}

void GatewayRuntime::ConnectionLost() {
  std::lock_guard lock(mutex_);
  connected_ = false;
  // The server failed this connection's runs when it ended; nobody waits for them any more.
  jobs_.clear();
  results_.clear();
  if (current_run_) cancel_current_ = true;
  changed_.notify_all();
}

void GatewayRuntime::RunJobs() {
  while (true) {
    v1::RunJob job;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (stopping_) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
      current_run_ = job.run_id();
      cancel_current_ = false;
    }
    spdlog::info("gateway {}: run {} for {} s", options_.gateway_id, job.run_id(), job.seconds());
    std::uint64_t first = 0, last = 0;
    const RunReport report = ExecuteRun(swarm_, job, options_.pacing, [this] { return RunShouldStop(); },
                                        [&](std::vector<TrajectoryFrame> frames) {
      return KeepWindow(job, std::move(frames), &first, &last);
    });
    v1::GatewayMessage message;
    v1::RunResult& result = *message.mutable_run_result();
    result.set_run_id(job.run_id());
    result.set_outcome(report.outcome);
    result.set_message(report.message);
    result.set_first_sequence(first);
    result.set_last_sequence(last);
    result.set_seconds(report.robot_seconds);
    spdlog::info("gateway {}: run {} {} after {} s of robot time, windows {}–{}{}", options_.gateway_id, job.run_id(),
                 v1::RunResult::Outcome_Name(report.outcome), report.robot_seconds, first, last,
                 report.message.empty() ? "" : ": " + report.message);
    std::lock_guard lock(mutex_);
    current_run_.reset();
    if (report.outcome == v1::RunResult::COMPLETED) ++summary_.runs_completed;
    if (report.outcome == v1::RunResult::CANCELLED) ++summary_.runs_cancelled;
    if (report.outcome == v1::RunResult::FAILED) ++summary_.runs_failed;
    if (connected_) results_.push_back(std::move(message));
    changed_.notify_all();
  }
}

bool GatewayRuntime::RunShouldStop() {
  std::lock_guard lock(mutex_);
  return stopping_ || cancel_current_;
}

Status GatewayRuntime::KeepWindow(const v1::RunJob& job, std::vector<TrajectoryFrame> frames, std::uint64_t* first,
                                  std::uint64_t* last) {
  v1::TelemetryWindow window;
  window.set_gateway_id(options_.gateway_id);
  window.set_platform(swarm_.description().name);
  // The server stored the run's behaviour before sending the job: the windows are filed under it.
  if (job.behaviour_id() != 0) window.set_behaviour_id(job.behaviour_id());
  for (const TrajectoryFrame& frame : frames) contract::ToProto(frame, window.add_frames());
  // Continues above every sequence spooled or held by the server (Registered raises the spool's mark).
  // Blocks while the spool is full: flow control. Gives up when the run is cancelled or the gateway stops.
  Result<std::uint64_t> sequence = spool_.AppendNext(std::move(window), [this] { return RunShouldStop(); });
  if (!sequence.ok()) return sequence.status();
  if (*first == 0) *first = *sequence;
  *last = *sequence;
  std::lock_guard lock(mutex_);
  ++summary_.windows_produced;
  changed_.notify_all();
  return Status::Ok();
}

}  // namespace comot::gateway
