// The project's key-frame reference kick written as a B-Human .kmc file (docs/kmc.md,
// "Export"), so that a team can load it in their framework.
//
// The reference kick is not made of .kmc phases (its CoM shift is a quintic, its kick foot a
// C1 chain with unequal durations, which the .kmc join rule would bend: kmc_motion.h), so it is
// exported sampled: the KickEngine (KickType::kKeyframe) is run kinematically (each cycle's
// measurement is the previous command, the torso tilt that of the support sole flat on the
// floor) from the "stand" pose for the nominal ball, and every control cycle becomes one phase
// of dt whose end point (<channel>2) is the cycle's value of every channel (KmcChannelValues:
// soles, sole rotations, elbows, forearms, head; the CoM turned into the support sole) and
// whose inner point (<channel>1) gives the Catmull-Rom tangent (x_{n+1} - x_{n-1}) / (2 dt).
// All phases lasting the same dt, the release's join rule is C1 and the read-back curve passes
// through every sample: at t = n dt (continuous clock) the file gives the reference kick's
// values exactly (up to the 17 significant digits written, i.e. exactly).
// The gains are 0 (the reference kick has no PID of its own: the CoM path is already
// balanced), the support foot the right one for a left kick (standLeft = false).
#pragma once

#include <vector>

#include "kickstack/kick_engine.h"
#include "kickstack/kmc_kick.h"
#include "kickstack/kmc_motion.h"
#include "robot_model/leg_ik.h"

namespace kickbench::kickstack {

struct ReferenceKickSamples {
  double dt_s = 0.01;
  robot_model::Side leg = robot_model::Side::kLeft;
  std::vector<Eigen::VectorXd> commands;  // per cycle from the end of the settle (num_joints, rad)
  std::vector<KmcOrigins> values;         // the channels of each command (file units)
};

// The key-frame reference kick of `resources` with `leg`, run kinematically (see above).
ReferenceKickSamples SampleReferenceKick(std::shared_ptr<const KickEngineResources> resources, robot_model::Side leg);

// The samples as a .kmc motion (one phase per cycle interval); `name` becomes its name.
KmcMotion ReferenceKickAsKmc(const ReferenceKickSamples& samples, const std::string& name);

}  // namespace kickbench::kickstack
