#include "kickstack/zmp.h"

namespace kickbench::kickstack {

Eigen::Vector2d CartTableZmp(const Eigen::Vector3d& p_SCom, const Eigen::Vector2d& a_SCom_xy,
                             double gravity_mps2) {
  return p_SCom.head<2>() - (p_SCom.z() / gravity_mps2) * a_SCom_xy;
}

Eigen::Vector2d TiltComOffset(const TorsoTilt& model, const TorsoTilt& measured,
                              const Eigen::Vector2d& gain_m_per_rad) {
  return {gain_m_per_rad.x() * (model.pitch_rad - measured.pitch_rad),
          gain_m_per_rad.y() * (model.roll_rad - measured.roll_rad)};
}

Eigen::Vector2d TiltAugmentedCom(const Eigen::Vector2d& p_SCom_xy, const TorsoTilt& model,
                                 const TorsoTilt& measured,
                                 const Eigen::Vector2d& gain_m_per_rad) {
  return p_SCom_xy + TiltComOffset(model, measured, gain_m_per_rad);
}

Eigen::Vector2d TiltAugmentedZmp(const Eigen::Vector3d& p_SCom, const Eigen::Vector2d& a_STorso_xy,
                                 const TorsoTilt& model, const TorsoTilt& measured,
                                 const Eigen::Vector2d& gain_m_per_rad, double gravity_mps2) {
  const Eigen::Vector2d com = TiltAugmentedCom(p_SCom.head<2>(), model, measured, gain_m_per_rad);
  return com - (p_SCom.z() / gravity_mps2) * a_STorso_xy;
}

}  // namespace kickbench::kickstack
