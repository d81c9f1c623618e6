// How the server commands' tables show comot.v1 values: timestamps, labels, counts and parameters.
// The values themselves cross by the contract (contract/types_conversion.h), as they do in comotd.
#pragma once

#include <string>

#include <google/protobuf/timestamp.pb.h>

#include "comot/v1/jobs.pb.h"
#include "comot/v1/types.pb.h"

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

// Up to six significant digits: "0.25", "1200", "1.5e-05".
std::string Number(double value);

// "Ws=0.1,Wa=0.5,..." as the offline commands print configurations; the contract's error in
// parentheses for parameters a message leaves out.
std::string FormatProtoParams(const v1::SwarmParams& params);

}  // namespace comot::cli
