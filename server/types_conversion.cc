#include "server/types_conversion.h"

#include <limits>

namespace comot::server {

Result<std::string> LabelFromProto(int label, std::string_view field) {
  switch (label) {
    case v1::LABEL_UNLABELLED: return std::string("unlabelled");
    case v1::LABEL_RANDOM: return std::string("random");
    case v1::LABEL_COLLECTIVE: return std::string("collective");
    default: return Status::InvalidArgument(std::string(field) + ": " + std::to_string(label) + " is not a Label");
  }
}

v1::Label LabelToProto(std::string_view name) {
  if (name == "random") return v1::LABEL_RANDOM;
  if (name == "collective") return v1::LABEL_COLLECTIVE;
  return v1::LABEL_UNLABELLED;
}

void ToProto(const BehaviourCounts& counts, v1::BehaviourCounts* out) {
  out->set_random(static_cast<std::uint64_t>(counts.random));
  out->set_collective(static_cast<std::uint64_t>(counts.collective));
  out->set_unlabelled(static_cast<std::uint64_t>(counts.unlabelled));
}

void ToProto(const BehaviourRecord& b, v1::Behaviour* out) {
  out->set_id(b.id);
  out->set_platform(b.platform);
  out->set_name(b.name);
  out->set_origin(b.origin == "preset"      ? v1::BEHAVIOUR_ORIGIN_PRESET
                  : b.origin == "sampled"   ? v1::BEHAVIOUR_ORIGIN_SAMPLED
                  : b.origin == "tuned"     ? v1::BEHAVIOUR_ORIGIN_TUNED
                  : b.origin == "telemetry" ? v1::BEHAVIOUR_ORIGIN_TELEMETRY
                                            : v1::BEHAVIOUR_ORIGIN_UNSPECIFIED);
  out->set_label(LabelToProto(b.label));
  ToProto(b.params, out->mutable_params());
  out->set_window_count(static_cast<std::uint64_t>(b.window_count));
  SetTimestamp(b.created_at_ms, out->mutable_created_at());
}

Result<int> VersionFromProto(std::int64_t version, std::string_view platform) {
  if (version < std::numeric_limits<int>::min() || version > std::numeric_limits<int>::max()) {
    return Status::NotFound("platform " + std::string(platform) + " has no library version " + std::to_string(version));
  }
  return static_cast<int>(version);
}

Result<std::optional<int>> OptionalVersionFromProto(bool present, std::int64_t version, std::string_view platform) {
  if (!present) return std::optional<int>();
  Result<int> number = VersionFromProto(version, platform);
  if (!number.ok()) return number.status();
  return std::optional<int>(*number);
}

}  // namespace comot::server
