#include "tests/reliability/fuzz/window_pipeline.h"

#include <cstdint>
#include <string>
#include <vector>

#include "data/bundled_data.h"
#include "engine/platform/platform_json.h"
#include "server/core/stored_frames.h"
#include "server/core/telemetry_window.h"
#include "server/telemetry_conversion.h"
#include "storage/frames_codec.h"
#include "tests/reliability/fuzz/fuzz_check.h"

namespace comot::fuzz {
namespace {

const std::vector<PlatformDescription>& BundledPlatforms() {
  static const std::vector<PlatformDescription> platforms = [] {
    Result<std::vector<PlatformDescription>> parsed = ParsePlatforms(embedded::PlatformsJson());
    if (!parsed.ok()) Fail("data/platforms.json does not parse: " + parsed.status().message());
    return *std::move(parsed);
  }();
  return platforms;
}

// PlatformCatalog::Description over the bundled platforms.
Result<PlatformDescription> Description(const std::string& name) {
  for (const PlatformDescription& platform : BundledPlatforms()) {
    if (platform.name == name) return platform;
  }
  return Status::NotFound("platform " + name + " does not exist");
}

// The store keeps x, y, vx, vy as float32 and the seconds as they are.
void ExpectStoredAsSent(const std::vector<TrajectoryFrame>& sent, const DecodedFrames& stored) {
  if (stored.frames.size() != sent.size() || stored.seconds.size() != sent.size()) {
    Fail("the stored blob decodes to another number of frames");
  }
  for (size_t f = 0; f < sent.size(); ++f) {
    const SwarmFrame& a = sent[f].swarm;
    const SwarmFrame& b = stored.frames[f];
    if (stored.seconds[f] != sent[f].seconds || b.size() != a.size()) Fail("frame " + std::to_string(f) + " changed");
    for (size_t r = 0; r < a.size(); ++r) {
      if (b.x[r] != static_cast<float>(a.x[r]) || b.y[r] != static_cast<float>(a.y[r]) ||
          b.vx[r] != static_cast<float>(a.vx[r]) || b.vy[r] != static_cast<float>(a.vy[r])) {
        Fail("frame " + std::to_string(f) + " robot " + std::to_string(r) + " is not stored as float32 of what was sent");
      }
    }
  }
}

Status Judge(const v1::TelemetryWindow& window) {
  Result<TelemetryWindowInput> input = server::WindowFromProto(window);
  if (!input.ok()) return input.status();
  Result<PlatformDescription> platform = Description(input->platform);
  if (!platform.ok()) return platform.status();
  COMOT_RETURN_IF_ERROR(ValidateWindowInput(*input, *platform));
  Result<std::vector<std::uint8_t>> blob = EncodeTrajectoryFrames(input->frames);
  if (!blob.ok()) Fail("a window the checks accept does not encode: " + blob.status().message());
  Result<DecodedFrames> stored = DecodeFrames(*blob, platform->agent_count, static_cast<int>(input->frames.size()));
  if (!stored.ok()) Fail("an encoded window does not decode: " + stored.status().message());
  ExpectStoredAsSent(input->frames, *stored);
  return Status::Ok();
}

}  // namespace

Status AcknowledgeAsServer(const v1::TelemetryWindow& window, v1::WindowAck* ack) {
  Status verdict = Judge(window);
  if (verdict.ok()) {
    server::ToProto(WindowReceipt{window.gateway_id(), static_cast<std::int64_t>(window.sequence()),
                                  WindowOutcome::kAccepted, Status::Ok(), 1, window.behaviour_id()},
                    ack);
  } else {
    server::RejectedAck(window, verdict, ack);
  }
  return verdict;
}

}  // namespace comot::fuzz
