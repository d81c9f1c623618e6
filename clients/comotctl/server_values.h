// comot.v1 values in the server commands: the parameters between engine and wire, and how tables
// show timestamps, labels, counts and parameters.
#pragma once

#include <string>

#include <google/protobuf/timestamp.pb.h>

#include "comot/v1/jobs.pb.h"
#include "comot/v1/types.pb.h"
#include "engine/platform/swarm_params.h"

namespace comot::cli {

// "2024-05-01 12:34:56Z" (UTC, to the second), or "-" when unset.
std::string FormatTimestamp(const google::protobuf::Timestamp& timestamp);

// "random", "collective" or "unlabelled".
std::string LabelName(v1::Label label);

// "3 random, 2 collective, 1 unlabelled".
std::string FormatCounts(const v1::BehaviourCounts& counts);

// "RUNNING", "SUCCEEDED", ...; "GROW_LIBRARY", ...
std::string JobStateName(v1::Job::State state);
std::string JobKindName(v1::Job::Kind kind);

// The 11 parameters between the engine's struct and the wire; FromProto reads an absent parameter
// as NaN, so it can never pass for a real zero.
v1::SwarmParams ToProto(const SwarmParams& params);
SwarmParams FromProto(const v1::SwarmParams& params);

// Up to six significant digits: "0.25", "1200", "1.5e-05".
std::string Number(double value);

// "Ws=0.1,Wa=0.5,..." as the offline commands print configurations.
std::string FormatProtoParams(const v1::SwarmParams& params);

}  // namespace comot::cli
