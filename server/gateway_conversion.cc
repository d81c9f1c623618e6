#include "server/gateway_conversion.h"

#include "server/types_conversion.h"

namespace comot::server {
namespace {

constexpr std::uint32_t kWindowTicks = 10;

}  // namespace

GatewayRegistration RegistrationFromProto(const v1::Register& registration) {
  return {registration.gateway_id(), registration.platform(), SaturatedInt(registration.robots()),
          registration.arena_width(), registration.arena_height()};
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
