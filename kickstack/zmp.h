// The ZMP estimation formulas of paper section 3 that need no robot model: the estimator
// (which brings the motor model, forward kinematics and the IMU) only assembles these.
//
// Cart-table ZMP (Kajita et al.; paper eq. 4), support-sole frame S, SI units:
//   zmp_xy = c_xy - (c_z / g) c''_xy
// Tilt augmentation (paper: "P dTheta = P (gamma - phi)", gamma the torso orientation the motor
// model expects, phi the one the IMU measures; Alcaraz-Jimenez et al. 2013), as released in
// B-Human's ZmpProvider::calcRotZmp with comP = (30, -30) mm/rad:
//   c_x' = c_x + P_x (pitch_model - pitch_measured),  P_x =  0.030 m/rad
//   c_y' = c_y + P_y (roll_model  - roll_measured),   P_y = -0.030 m/rad
// i.e. c_x' = c_x - 30 mm/rad (pitch_imu - pitch_model), c_y' = c_y + 30 mm/rad (roll_imu -
// roll_model), the reference's formulas. Paper eq. 5 (final ZMP) then uses c' in place of c and
// the IMU's torso acceleration o'' in place of c''. The same offset P (gamma - phi) is
// subtracted from the balancer's output CoM (kickstack reference, "ZMP estimation").
//
// Angle convention: right-handed about the S axes (x forward, y left, z up): roll about x,
// positive when the torso leans to the right (-y); pitch about y, positive when it leans
// forward (+x). This is also B-Human's (its fall detector calls angle.y > 0 "front", angle.x
// < 0 "left") and NAOqi's. Consequence, worth knowing: with the released signs the augmented
// CoM moves AGAINST the measured excess tilt, 30 mm per rad (leaning 0.1 rad further forward
// than the model moves c_x' back by 3 mm; leaning further right moves c_y' left). Pass the
// negated gain (-0.030, +0.030) to move it with the tilt. See docs/balance.md.
//
// All functions are pure and thread-safe.
#pragma once

#include <Eigen/Core>

namespace kickbench::kickstack {

inline constexpr double kStandardGravity = 9.80665;  // m/s^2
// The released tilt gain P (m per rad), x from pitch, y from roll (see above).
inline constexpr double kReleasedTiltGainX_m_per_rad = 0.030;
inline constexpr double kReleasedTiltGainY_m_per_rad = -0.030;
inline Eigen::Vector2d ReleasedTiltGain() {
  return {kReleasedTiltGainX_m_per_rad, kReleasedTiltGainY_m_per_rad};
}

// Torso orientation (rad, right-handed about the support-sole axes, see above).
struct TorsoTilt {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

// Cart-table ZMP (m, frame S) from the CoM p_SCom (3, m; c_z is its height above the sole) and
// its horizontal acceleration a_SCom_xy (2, m/s^2; or the torso acceleration, paper eq. 5).
// Precondition: gravity_mps2 > 0.
Eigen::Vector2d CartTableZmp(const Eigen::Vector3d& p_SCom, const Eigen::Vector2d& a_SCom_xy,
                             double gravity_mps2 = kStandardGravity);

// The tilt offset P (gamma - phi) (2, m): x from the pitch difference, y from the roll one.
// gain_m_per_rad: (P_x, P_y), released (0.030, -0.030).
Eigen::Vector2d TiltComOffset(const TorsoTilt& model, const TorsoTilt& measured,
                              const Eigen::Vector2d& gain_m_per_rad = ReleasedTiltGain());

// The augmented CoM c_xy + TiltComOffset (2, m, frame S).
Eigen::Vector2d TiltAugmentedCom(const Eigen::Vector2d& p_SCom_xy, const TorsoTilt& model,
                                 const TorsoTilt& measured,
                                 const Eigen::Vector2d& gain_m_per_rad = ReleasedTiltGain());

// Paper eq. 5: the cart-table ZMP of the augmented CoM, c' - (c_z / g) a_xy (2, m, frame S).
Eigen::Vector2d TiltAugmentedZmp(const Eigen::Vector3d& p_SCom, const Eigen::Vector2d& a_STorso_xy,
                                 const TorsoTilt& model, const TorsoTilt& measured,
                                 const Eigen::Vector2d& gain_m_per_rad = ReleasedTiltGain(),
                                 double gravity_mps2 = kStandardGravity);

}  // namespace kickbench::kickstack
