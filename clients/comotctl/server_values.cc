#include "clients/comotctl/server_values.h"

#include <cstdio>
#include <ctime>
#include <limits>

#include "clients/comotctl/cli_support.h"

namespace comot::cli {
namespace {

// The proto's fields in SwarmParams order, so conversions cannot pair a value with another name.
struct ProtoParam {
  double (v1::SwarmParams::*get)() const;
  bool (v1::SwarmParams::*has)() const;
  void (v1::SwarmParams::*set)(double);
};
constexpr ProtoParam kProtoParams[kParamCount] = {
    {&v1::SwarmParams::ws, &v1::SwarmParams::has_ws, &v1::SwarmParams::set_ws},
    {&v1::SwarmParams::wa, &v1::SwarmParams::has_wa, &v1::SwarmParams::set_wa},
    {&v1::SwarmParams::wc, &v1::SwarmParams::has_wc, &v1::SwarmParams::set_wc},
    {&v1::SwarmParams::vmax, &v1::SwarmParams::has_vmax, &v1::SwarmParams::set_vmax},
    {&v1::SwarmParams::vmin, &v1::SwarmParams::has_vmin, &v1::SwarmParams::set_vmin},
    {&v1::SwarmParams::rs, &v1::SwarmParams::has_rs, &v1::SwarmParams::set_rs},
    {&v1::SwarmParams::rc, &v1::SwarmParams::has_rc, &v1::SwarmParams::set_rc},
    {&v1::SwarmParams::ra, &v1::SwarmParams::has_ra, &v1::SwarmParams::set_ra},
    {&v1::SwarmParams::ps, &v1::SwarmParams::has_ps, &v1::SwarmParams::set_ps},
    {&v1::SwarmParams::pc, &v1::SwarmParams::has_pc, &v1::SwarmParams::set_pc},
    {&v1::SwarmParams::pa, &v1::SwarmParams::has_pa, &v1::SwarmParams::set_pa},
};

}  // namespace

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

v1::SwarmParams ToProto(const SwarmParams& params) {
  v1::SwarmParams out;
  for (int i = 0; i < kParamCount; ++i) (out.*kProtoParams[i].set)(params.values[i]);
  return out;
}

SwarmParams FromProto(const v1::SwarmParams& params) {
  SwarmParams out;
  for (int i = 0; i < kParamCount; ++i) {
    out.values[i] = (params.*kProtoParams[i].has)() ? (params.*kProtoParams[i].get)()
                                                     : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string FormatProtoParams(const v1::SwarmParams& params) { return FormatParams(FromProto(params)); }

}  // namespace comot::cli
