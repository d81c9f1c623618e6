// The shared vocabulary of proto/comot/v1/types.proto ↔ the core's types. The engine's types cross
// by the contract (contract/types_conversion.h), which comotctl and comot-gateway share; the rest —
// labels, stored behaviours, version numbers — is the store's vocabulary and the server's alone.
//
// Proto → core conversions check only what the wire form can get wrong and the core cannot see — an
// enum value this server does not know, a number too large for the core's integer. Everything else
// is the core's to judge, so every front end and every path into the core applies the same rules
// with the same messages.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "comot/v1/types.pb.h"
#include "contract/types_conversion.h"
#include "engine/common/status.h"
#include "server/core/platform_catalog.h"

namespace comot::server {

using contract::DescriptionFromProto;
using contract::FramesFromProto;
using contract::ParamsFromProto;
using contract::SaturatedInt;
using contract::SetTimestamp;
using contract::ToProto;

// The store's label names: "random", "collective", "unlabelled". INVALID_ARGUMENT naming `field`
// for an enum number this server does not know.
Result<std::string> LabelFromProto(int label, std::string_view field);
v1::Label LabelToProto(std::string_view name);

void ToProto(const BehaviourCounts& counts, v1::BehaviourCounts* out);
void ToProto(const BehaviourRecord& behaviour, v1::Behaviour* out);

// A library version number of the wire (int64) as the core's int. A number no int can hold names no
// stored version: NOT_FOUND, as for any other unknown version.
Result<int> VersionFromProto(std::int64_t version, std::string_view platform);
Result<std::optional<int>> OptionalVersionFromProto(bool present, std::int64_t version, std::string_view platform);

}  // namespace comot::server
