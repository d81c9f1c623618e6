// The wire forms of the engine's types — proto/comot/v1/types.proto ↔ SwarmParams,
// PlatformDescription and TrajectoryFrame — written once for every program that speaks comot.v1:
// comotd's front ends, comotctl and comot-gateway.
//
// Proto → engine conversions check only what the wire form can get wrong and the engine cannot see —
// a parameter left out (proto3 would read it as 0), a number too large for an int. Everything else
// (bounds, finite values, frame shapes, counts) is the receiver's core to judge, so every path into
// it applies the same rules with the same messages.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include <google/protobuf/repeated_ptr_field.h>
#include <google/protobuf/timestamp.pb.h>

#include "comot/v1/types.pb.h"
#include "engine/common/status.h"
#include "engine/platform/platform_description.h"
#include "engine/platform/swarm_platform.h"

namespace comot::contract {

// All 11 parameters must be set: INVALID_ARGUMENT "<field>.ws is missing".
Result<SwarmParams> ParamsFromProto(const v1::SwarmParams& params, std::string_view field);
void ToProto(const SwarmParams& params, v1::SwarmParams* out);

// All 11 bounds must be set: INVALID_ARGUMENT "<field>.bounds.ws is missing".
Result<PlatformDescription> DescriptionFromProto(const v1::PlatformDescription& description, std::string_view field);
void ToProto(const PlatformDescription& description, v1::PlatformDescription* out);

// Frames as the engine holds them; their shape (robots per frame, finite values) is the receiver's to check.
std::vector<TrajectoryFrame> FramesFromProto(const google::protobuf::RepeatedPtrField<v1::Frame>& frames);
void ToProto(const TrajectoryFrame& frame, v1::Frame* out);

// An unsigned count of the wire as an int. Counts no int holds are as far out of range as any the
// core refuses, so saturating keeps the core's message ("… exceeds …") instead of wrapping to a
// negative number.
int SaturatedInt(std::uint32_t value);

void SetTimestamp(std::int64_t unix_ms, google::protobuf::Timestamp* out);

}  // namespace comot::contract
