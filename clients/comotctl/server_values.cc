#include "clients/comotctl/server_values.h"

#include <cstdio>
#include <ctime>

#include "clients/comotctl/cli_support.h"
#include "contract/types_conversion.h"

namespace comot::cli {
std::string FormatTimestamp(const google::protobuf::Timestamp& timestamp) {
  if (timestamp.seconds() == 0 && timestamp.nanos() == 0) return "-";
  const std::time_t seconds = static_cast<std::time_t>(timestamp.seconds());
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%SZ", &utc);
  return buffer;
}

std::string LabelName(v1::Label label) {
  switch (label) {
    case v1::LABEL_RANDOM: return "random";
    case v1::LABEL_COLLECTIVE: return "collective";
    default: return "unlabelled";
  }
}

std::string FormatCounts(const v1::BehaviourCounts& counts) {
  return std::to_string(counts.random()) + " random, " + std::to_string(counts.collective()) + " collective, " +
         std::to_string(counts.unlabelled()) + " unlabelled";
}

std::string JobStateName(v1::Job::State state) { return v1::Job::State_Name(state); }
std::string JobKindName(v1::Job::Kind kind) { return v1::Job::Kind_Name(kind); }

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string FormatProtoParams(const v1::SwarmParams& params) {
  Result<SwarmParams> values = contract::ParamsFromProto(params, "params");
  return values.ok() ? FormatParamAssignments(*values) : "(" + values.status().message() + ")";
}

}  // namespace comot::cli
