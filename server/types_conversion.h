// The shared vocabulary of proto/comot/v1/types.proto ↔ the engine's and the core's types.
//
// Proto → core conversions check only what the wire form can get wrong and the core cannot see — a
// parameter left out (proto3 would read it as 0), a number too large for the core's integer, an enum
// value this server does not know. Everything else (bounds, finite values, frame shapes, counts) is
// the core's to judge, so every front end and every path into the core applies the same rules with
// the same messages.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <google/protobuf/repeated_ptr_field.h>
#include <google/protobuf/timestamp.pb.h>

#include "comot/v1/types.pb.h"
#include "engine/common/status.h"
#include "engine/platform/platform_description.h"
#include "engine/platform/swarm_platform.h"
#include "server/core/platform_catalog.h"

namespace comot::server {

// All 11 parameters must be set: INVALID_ARGUMENT "<field>.ws is missing".
Result<SwarmParams> ParamsFromProto(const v1::SwarmParams& params, std::string_view field);
void ToProto(const SwarmParams& params, v1::SwarmParams* out);

// All 11 bounds must be set: INVALID_ARGUMENT "<field>.bounds.ws is missing".
Result<PlatformDescription> DescriptionFromProto(const v1::PlatformDescription& description, std::string_view field);
void ToProto(const PlatformDescription& description, v1::PlatformDescription* out);

// Frames as the core takes them; their shape (robots per frame, finite values) is checked there.
std::vector<TrajectoryFrame> FramesFromProto(const google::protobuf::RepeatedPtrField<v1::Frame>& frames);
void ToProto(const TrajectoryFrame& frame, v1::Frame* out);

// The store's label names: "random", "collective", "unlabelled". INVALID_ARGUMENT naming `field`
// for an enum number this server does not know.
Result<std::string> LabelFromProto(int label, std::string_view field);
v1::Label LabelToProto(std::string_view name);

void ToProto(const BehaviourCounts& counts, v1::BehaviourCounts* out);
void ToProto(const BehaviourRecord& behaviour, v1::Behaviour* out);

// An unsigned count of the wire as the core's int. Counts no int holds are as far out of range as
// any the core refuses, so saturating keeps the core's message ("… exceeds …") instead of wrapping
// to a negative number.
int SaturatedInt(std::uint32_t value);

void SetTimestamp(std::int64_t unix_ms, google::protobuf::Timestamp* out);

// A library version number of the wire (int64) as the core's int. A number no int can hold names no
// stored version: NOT_FOUND, as for any other unknown version.
Result<int> VersionFromProto(std::int64_t version, std::string_view platform);
Result<std::optional<int>> OptionalVersionFromProto(bool present, std::int64_t version, std::string_view platform);

}  // namespace comot::server
