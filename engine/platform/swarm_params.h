// SwarmParams: the 11 Boid Guidance Algorithm parameters, in the paper's order
// S = (Ws, Wa, Wc, Vmax, Vmin, Rs, Rc, Ra, Ps, Pc, Pa). The same struct describes boids and robots;
// only the platform's bounds and units differ.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace comot {

enum class Param : int { kWs, kWa, kWc, kVmax, kVmin, kRs, kRc, kRa, kPs, kPc, kPa };
inline constexpr int kParamCount = 11;

inline constexpr std::array<std::string_view, kParamCount> kParamNames = {
    "Ws", "Wa", "Wc", "Vmax", "Vmin", "Rs", "Rc", "Ra", "Ps", "Pc", "Pa"};

// Case-insensitive lookup of a parameter by its short name ("ws", "Vmax", ...).
std::optional<Param> ParamFromName(std::string_view name);

struct SwarmParams {
  std::array<double, kParamCount> values{};

  double& operator[](Param p) { return values[static_cast<int>(p)]; }
  double operator[](Param p) const { return values[static_cast<int>(p)]; }
  bool operator==(const SwarmParams&) const = default;
};

}  // namespace comot
