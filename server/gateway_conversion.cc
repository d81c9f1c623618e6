#include "server/gateway_conversion.h"

#include <limits>

#include "server/types_conversion.h"

namespace comot::server {
namespace {

constexpr std::uint32_t kWindowTicks = 10;

}  // namespace

Result<GatewayRegistration> RegistrationFromProto(const v1::Register& registration) {
  const std::string& software = registration.software();
  if (software.size() > kMaxSoftwareBytes) {
    return Status::InvalidArgument("register.software has " + std::to_string(software.size()) +
                                   " bytes, more than the " + std::to_string(kMaxSoftwareBytes) + " allowed");
  }
  for (size_t i = 0; i < software.size(); ++i) {
    const auto byte = static_cast<unsigned char>(software[i]);
    if (byte < 0x20 || byte == 0x7f) {
      return Status::InvalidArgument("register.software must be one line of printable text, but byte " +
                                     std::to_string(i) + " is the control character " + std::to_string(byte));
    }
  }
  return GatewayRegistration{registration.gateway_id(), registration.platform(), SaturatedInt(registration.robots()),
                             registration.arena_width(), registration.arena_height()};
}

GatewayRunResult RunResultFromProto(const v1::RunResult& result) {
  auto sequence = [](std::uint64_t value) {
    return value > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) ? std::int64_t{0}
                                                                                        : static_cast<std::int64_t>(value);
  };
  GatewayRunResult out;
  out.run_id = result.run_id();
  switch (result.outcome()) {
    case v1::RunResult::COMPLETED: out.outcome = GatewayRunResult::Outcome::kCompleted; break;
    case v1::RunResult::CANCELLED: out.outcome = GatewayRunResult::Outcome::kCancelled; break;
    default: out.outcome = GatewayRunResult::Outcome::kFailed; break;
  }
  out.message = result.outcome() == v1::RunResult::FAILED ? result.message()
                : result.outcome() == v1::RunResult::OUTCOME_UNSPECIFIED
                    ? "the gateway reported no outcome"
                    : "";
  out.first_sequence = sequence(result.first_sequence());
  out.last_sequence = sequence(result.last_sequence());
  return out;
}

void ToProto(const RunJob& job, v1::RunJob* out) {
  out->set_run_id(job.run_id);
  out->set_job_id(job.job_id);
  out->set_behaviour_id(job.behaviour_id);
  ToProto(job.params, out->mutable_params());
  out->set_seconds(job.ticks * job.tick_seconds);
  out->set_window_ticks(kWindowTicks);
  out->set_seed(job.seed);
  out->set_reset(true);
}

void ToProto(const RunCancellation& cancellation, v1::CancelRun* out) { out->set_run_id(cancellation.run_id); }

}  // namespace comot::server
