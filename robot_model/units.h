// Angle units for the boundaries (SI inside the code: radians). One definition for every
// folder above robot_model: x_deg * kRadPerDeg is in rad, x_rad * kDegPerRad in deg.
#pragma once

#include <numbers>

namespace kickbench {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace kickbench
