#include "storage/validation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/platform/platform_description.h"

namespace comot {
namespace {

constexpr std::size_t kMaxIdentifierLength = 128;
constexpr std::size_t kMaxNameLength = 256;

std::string Quoted(std::string_view value) { return "'" + std::string(value) + "'"; }

}  // namespace

Status ValidatePlatformName(std::string_view name) { return ValidatePlatformName("platform name", name); }

Status ValidateIdentifier(std::string_view field, std::string_view value) {
  const bool well_formed = !value.empty() && value.size() <= kMaxIdentifierLength &&
                           std::all_of(value.begin(), value.end(), [](char c) { return c > ' ' && c < 127; });
  if (well_formed) return Status::Ok();
  return Status::InvalidArgument(std::string(field) + " " + Quoted(value) +
                                 " must be 1-128 printable ASCII characters without spaces");
}

Status ValidateName(std::string_view field, std::string_view value) {
  if (value.empty()) return Status::InvalidArgument(std::string(field) + " must not be empty");
  if (value.size() > kMaxNameLength) {
    return Status::InvalidArgument(std::string(field) + " must be at most 256 bytes, got " +
                                   std::to_string(value.size()));
  }
  const bool has_control = std::any_of(value.begin(), value.end(), [](char c) {
    return static_cast<unsigned char>(c) < ' ' || c == 127;
  });
  if (has_control) return Status::InvalidArgument(std::string(field) + " " + Quoted(value) + " has control characters");
  return Status::Ok();
}

Status ValidateOneOf(std::string_view field, std::string_view value, std::span<const std::string_view> allowed) {
  if (std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return Status::Ok();
  std::string choices;
  for (std::string_view choice : allowed) choices += (choices.empty() ? "" : ", ") + std::string(choice);
  return Status::InvalidArgument(std::string(field) + " " + Quoted(value) + " must be one of " + choices);
}

Status ValidateFiniteParams(const SwarmParams& params) {
  for (int i = 0; i < kParamCount; ++i) {
    if (!std::isfinite(params.values[static_cast<std::size_t>(i)])) {
      return Status::InvalidArgument("params." + std::string(kParamNames[static_cast<std::size_t>(i)]) +
                                     " must be finite");
    }
  }
  return Status::Ok();
}

}  // namespace comot
