#include "contract/types_conversion.h"

#include <limits>

namespace comot::contract {
namespace {

using google::protobuf::FieldDescriptor;

// SwarmParams and SwarmParamBounds number their fields 1–11 in the paper's order, as Param does.
const FieldDescriptor* ParamField(const google::protobuf::Descriptor* type, int param) {
  return type->FindFieldByNumber(param + 1);
}

std::string Missing(std::string_view field, const FieldDescriptor* which) {
  return std::string(field) + "." + which->name() + " is missing";
}

}  // namespace

Result<SwarmParams> ParamsFromProto(const v1::SwarmParams& params, std::string_view field) {
  const google::protobuf::Reflection* reflection = params.GetReflection();
  SwarmParams out;
  for (int p = 0; p < kParamCount; ++p) {
    const FieldDescriptor* f = ParamField(params.GetDescriptor(), p);
    if (!reflection->HasField(params, f)) return Status::InvalidArgument(Missing(field, f));
    out.values[p] = reflection->GetDouble(params, f);
  }
  return out;
}

void ToProto(const SwarmParams& params, v1::SwarmParams* out) {
  const google::protobuf::Reflection* reflection = out->GetReflection();
  for (int p = 0; p < kParamCount; ++p) {
    reflection->SetDouble(out, ParamField(out->GetDescriptor(), p), params.values[p]);
  }
}

namespace {

// RobotPhysics and CollectiveCriteria cross by the field names the messages share with them.
template <typename T, size_t N>
void NumbersFromProto(const google::protobuf::Message& message, const std::array<NamedField<T>, N>& fields, T& out) {
  const google::protobuf::Reflection* reflection = message.GetReflection();
  for (const auto& [name, member] : fields) {
    out.*member = reflection->GetDouble(message, message.GetDescriptor()->FindFieldByName(std::string(name)));
  }
}

template <typename T, size_t N>
void NumbersToProto(const std::array<NamedField<T>, N>& fields, const T& in, google::protobuf::Message* message) {
  const google::protobuf::Reflection* reflection = message->GetReflection();
  for (const auto& [name, member] : fields) {
    reflection->SetDouble(message, message->GetDescriptor()->FindFieldByName(std::string(name)), in.*member);
  }
}

}  // namespace

Result<PlatformDescription> DescriptionFromProto(const v1::PlatformDescription& description, std::string_view field) {
  PlatformDescription out;
  out.name = description.name();
  out.agent_count = SaturatedInt(description.agent_count());
  out.arena_width = description.arena_width();
  out.arena_height = description.arena_height();
  out.tick_seconds = description.tick_seconds();
  out.length_unit = description.length_unit();
  out.speed_unit = description.speed_unit();
  const v1::SwarmParamBounds& bounds = description.bounds();
  const google::protobuf::Reflection* reflection = bounds.GetReflection();
  const std::string bounds_field = std::string(field) + ".bounds";
  for (int p = 0; p < kParamCount; ++p) {
    const FieldDescriptor* f = ParamField(bounds.GetDescriptor(), p);
    if (!reflection->HasField(bounds, f)) return Status::InvalidArgument(Missing(bounds_field, f));
    const auto& bound = static_cast<const v1::ParamBounds&>(reflection->GetMessage(bounds, f));
    out.bounds[p] = {bound.min(), bound.max()};
  }
  NumbersFromProto(description.physics(), kRobotPhysicsFields, out.physics);
  if (description.has_collective()) NumbersFromProto(description.collective(), kCollectiveCriteriaFields, out.collective);
  return out;
}

void ToProto(const PlatformDescription& description, v1::PlatformDescription* out) {
  out->set_name(description.name);
  out->set_agent_count(static_cast<std::uint32_t>(description.agent_count));
  out->set_arena_width(description.arena_width);
  out->set_arena_height(description.arena_height);
  out->set_tick_seconds(description.tick_seconds);
  out->set_length_unit(description.length_unit);
  out->set_speed_unit(description.speed_unit);
  v1::SwarmParamBounds* bounds = out->mutable_bounds();
  const google::protobuf::Reflection* reflection = bounds->GetReflection();
  for (int p = 0; p < kParamCount; ++p) {
    auto* bound = static_cast<v1::ParamBounds*>(reflection->MutableMessage(bounds, ParamField(bounds->GetDescriptor(), p)));
    bound->set_min(description.bounds[p].min);
    bound->set_max(description.bounds[p].max);
  }
  if (description.physics.described()) NumbersToProto(kRobotPhysicsFields, description.physics, out->mutable_physics());
  if (description.collective.described()) {
    NumbersToProto(kCollectiveCriteriaFields, description.collective, out->mutable_collective());
  }
}

std::vector<TrajectoryFrame> FramesFromProto(const google::protobuf::RepeatedPtrField<v1::Frame>& frames) {
  std::vector<TrajectoryFrame> out(static_cast<size_t>(frames.size()));
  for (int f = 0; f < frames.size(); ++f) {
    const v1::Frame& frame = frames[f];
    TrajectoryFrame& to = out[static_cast<size_t>(f)];
    to.seconds = frame.seconds();
    const size_t robots = static_cast<size_t>(frame.robots_size());
    to.swarm.Resize(robots);
    to.heading.resize(robots);
    for (size_t r = 0; r < robots; ++r) {
      const v1::RobotState& robot = frame.robots(static_cast<int>(r));
      to.swarm.x[r] = robot.x();
      to.swarm.y[r] = robot.y();
      to.swarm.vx[r] = robot.vx();
      to.swarm.vy[r] = robot.vy();
      to.heading[r] = robot.heading();
    }
  }
  return out;
}

void ToProto(const TrajectoryFrame& frame, v1::Frame* out) {
  out->set_seconds(frame.seconds);
  for (size_t r = 0; r < frame.swarm.size(); ++r) {
    v1::RobotState* robot = out->add_robots();
    robot->set_x(frame.swarm.x[r]);
    robot->set_y(frame.swarm.y[r]);
    robot->set_vx(frame.swarm.vx[r]);
    robot->set_vy(frame.swarm.vy[r]);
    if (r < frame.heading.size()) robot->set_heading(frame.heading[r]);
  }
}

int SaturatedInt(std::uint32_t value) {
  return static_cast<int>(std::min<std::uint32_t>(value, std::numeric_limits<int>::max()));
}

void SetTimestamp(std::int64_t unix_ms, google::protobuf::Timestamp* out) {
  std::int64_t seconds = unix_ms / 1000;
  std::int64_t millis = unix_ms % 1000;
  if (millis < 0) {  // Timestamp's nanos are never negative
    --seconds;
    millis += 1000;
  }
  out->set_seconds(seconds);
  out->set_nanos(static_cast<std::int32_t>(millis * 1'000'000));
}

}  // namespace comot::contract
