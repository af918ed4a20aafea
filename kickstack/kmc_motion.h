// B-Human KickEngine motion files (.kmc): the reader, the motion they describe and its
// trajectories, as B-Human's released KickEngine gives them (Mueller, Laue, Roefer, "Kicking
// a Ball - Modeling Complex Dynamic Motions for Humanoid Robots", RoboCup 2010; B-Human code
// release 2014, Src/Modules/MotionControl/KickEngine/KickEngineParameters.cpp and
// KickEngineData.cpp). docs/kmc.md states every rule with its source; this header the ones
// code depends on.
//
// Syntax (B-Human's configuration maps, Src/Tools/Streams/InStreams):
//   file    = { entry }            entry = key "=" value ";"
//   value   = literal | "{" { entry } "}" | "[" [ value { "," value } [","] ] "]"
//   literal = a number, true/false, or a word; comments are // to the end of the line and
//             /* ... */. Errors are one line: "FILE:LINE: key 'phaseParameters[2].duration':
//             expected ..., got ..." (std::invalid_argument).
//
// Meaning (KickEngineParameters.cpp, calcControlPoints and getPosition):
//   Each phase k lasts duration_k ms and gives, per channel (the eight limbs leftFootTra,
//   leftFootRot, rightFootTra, rightFootRot, leftArmTra, leftHandRot, rightArmTra,
//   rightHandRot; comTra; headTra), two points: <channel>1 is the cubic Bezier's second inner
//   control point P2 and <channel>2 its END point P3. The curve of phase k > 0 starts at
//   phase k-1's end, P0_k = P3_{k-1}, and its first inner point continues the previous
//   tangent scaled by the durations the way the release does it:
//     P1_k = P3_{k-1} + (d_{k-1} / d_k) (P3_{k-1} - P2_{k-1}),
//   which makes the time derivative continuous only when d_{k-1} = d_k (the velocity jumps by
//   the factor (d_{k-1} / d_k)^2 otherwise; the tangent direction is kept). Phase 0 starts at
//   the origin at rest: P0_0 = P1_0 = origin. The engine takes the origins from the robot's
//   pose when the kick starts (KickEngineData::calculateOrigins), the CoM origin is (0, 0)
//   and the head origin the measured head angles; the file's footOrigin, armOrigin, ... are
//   read by B-Human's editor only (initFirstPhase()). The curve is evaluated with the phase
//   fraction u = time in phase / duration in [0, 1].
//
// Frames and units of the file: positions in mm in B-Human's robot frame H (origin midway
// between the two hip joints, x forward, y left, z up; axes parallel to the torso frame T),
// angles in rad, durations in ms. Feet: the sole point below the ankle; arms: the elbow;
// <foot>Rot: (roll added to the ankle roll, pitch added to the ankle pitch, HipYawPitch);
// <hand>Rot: the forearm's direction (kmc_kick.h); comTra: the CoM in H, turned into the
// support foot's orientation (x, y); headTra: (HeadPitch, HeadYaw). The structs below keep
// the file's units (mm, rad, ms), as the curves are defined in them; kmc_kick.h converts.
// Everything here is a value type; const functions are thread-safe.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "kickstack/bezier.h"

namespace kickbench::kickstack {

// The channels of a phase, in the order of B-Human's Phase::Limb followed by comTra and
// headTra (2-D channels use x, y; z is 0).
enum class KmcChannel {
  kLeftFootTra, kLeftFootRot, kRightFootTra, kRightFootRot,
  kLeftArmTra, kLeftHandRot, kRightArmTra, kRightHandRot,
  kCom, kHead
};
inline constexpr int kNumKmcChannels = 10;
inline constexpr int kNumKmcLimbs = 8;
// The file's key stem of a channel: "leftFootTra", ..., "comTra", "headTra".
const char* KmcChannelKey(KmcChannel channel);
inline bool IsPlanarKmcChannel(KmcChannel c) { return c == KmcChannel::kCom || c == KmcChannel::kHead; }

struct KmcPhase {
  int duration_ms = 0;  // > 0
  // Per channel: [0] = <channel>1 (P2), [1] = <channel>2 (P3, the phase's end); mm or rad.
  std::array<std::array<Eigen::Vector3d, 2>, kNumKmcChannels> points{};
  Eigen::Vector3d odometry_offset = Eigen::Vector3d::Zero();  // mm, mm, rad
  int line = 0;  // where the phase starts in the file (messages)
};

struct KmcMotion {
  std::string source;  // the file (messages, summary.json)
  std::string name;    // the file's stem (B-Human names a kick by its file)
  // Origins as written (B-Human's editor's start pose; the engine measures its own).
  Eigen::Vector3d foot_origin_mm = Eigen::Vector3d::Zero(), foot_rot_origin_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d arm_origin_mm = Eigen::Vector3d::Zero(), hand_rot_origin_rad = Eigen::Vector3d::Zero();
  Eigen::Vector2d com_origin_mm = Eigen::Vector2d::Zero(), head_origin_rad = Eigen::Vector2d::Zero();
  // The CoM balance gains (KickEngineData::balanceCOM): kp*, ki*, kd* in 1, 1/cycle, s.
  // Note the release's naming: the *x gains act on the lateral (y) CoM error and turn the hip
  // roll (rotation about x), the *y gains on the forward (x) error and the hip pitch.
  double kpx = 0, kix = 0, kdx = 0, kpy = 0, kiy = 0, kdy = 0;
  int preview = 150;         // cycles of the automatic CoM reference's look-ahead (autoComTra)
  bool loop = false;         // the motion repeats from its end until another is requested
  bool auto_com_tra = false; // CoM reference from the feet (calculatePreviewCom), not comTra
  bool ignore_head = false;  // the head is left to the head control (here: held)
  std::optional<bool> stand_left;  // later releases' standLeft (which foot supports)
  std::vector<KmcPhase> phases;    // at least one

  int duration_ms() const;
  // The foot that kicks: standLeft if given, else the foot whose sole rises more than 5 mm
  // above the other one in some phase (B-Human's mirrorIfNecessary threshold); true: left.
  bool KicksWithLeftFoot() const;
};

// Parses a .kmc file's text; `source` names it in messages (usually its path). Throws
// std::invalid_argument (one line: file, line, key, expected, got).
KmcMotion ParseKmc(std::string_view text, const std::string& source);
// Reads and parses a file (std::invalid_argument if it cannot be read).
KmcMotion LoadKmc(const std::filesystem::path& path);
// The file's text for `motion` (B-Human's layout, numbers with 17 significant digits so that
// they read back exactly).
std::string WriteKmc(const KmcMotion& motion);

// The start points of the curves (phase 0's P0 = P1), per channel, in the file's units.
using KmcOrigins = std::array<Eigen::Vector3d, kNumKmcChannels>;
// The file's own origins as B-Human's editor uses them (initFirstPhase()): the right side the
// mirror image of the left (translations (x, -y, z), rotations (-x, y, -z)).
KmcOrigins FileOrigins(const KmcMotion& motion);

// The motion's curves from given origins: one cubic Bezier per channel and phase, P0..P3 by
// the rules above. Positions in mm or rad, time in s (durations / 1000).
class KmcTrajectory {
 public:
  KmcTrajectory(const KmcMotion& motion, const KmcOrigins& origins);
  // The next loop of a looping motion (KickEngineData::checkPhaseTime): every channel starts
  // at the end of this one, the CoM at the last comTra end (initFirstPhaseLoop).
  KmcTrajectory NextLoop(const KmcMotion& motion, const Eigen::Vector2d& head_origin) const;

  int num_phases() const { return static_cast<int>(durations_s_.size()); }
  double phase_duration_s(int phase) const { return durations_s_.at(phase); }
  double duration_s() const { return start_s_.back(); }
  // Phase `phase` at fraction u in [0, 1] (clamped).
  CurvePoint At(KmcChannel channel, int phase, double u) const;
  // At time t_s since the start (continuous clock: phase k spans [T_k, T_k+1)); clamped to
  // [0, duration_s()], the end belongs to the last phase.
  CurvePoint AtTime(KmcChannel channel, double t_s) const;
  const CubicBezier& segment(KmcChannel channel, int phase) const;
  // A dynamic point (KickEngineData::addDynPoint, without its tangent rotation): phase `phase`
  // of `channel` ends at `point`, its P2 moves by the same offset, and the next phase starts
  // there with P1 = P3 + (d_{k+1} / d_k) (P3 - P2) (the release's factor here is the inverse
  // of calcControlPoints'). File units.
  void SetEndPoint(KmcChannel channel, int phase, const Eigen::Vector3d& point);
  const Eigen::Vector3d& end(KmcChannel channel) const;

 private:
  std::array<std::vector<CubicBezier>, kNumKmcChannels> segments_;
  std::vector<double> durations_s_, start_s_;
};

// B-Human's phase clock (KickEngineData::checkPhaseTime, calcPhaseState): each cycle the time
// since the phase's start stamp is compared with the duration; once it is exceeded the next
// phase starts with its stamp at the current cycle (the overshoot is dropped). A phase of d ms
// is thus sampled at 0, dt, ..., and lasts floor(d / dt) + 1 cycles: its end point and the
// next phase's start point are both sampled, so every phase lasts up to a cycle longer than
// written.
class KmcPhaseClock {
 public:
  enum class Mode { kBHuman, kContinuous };
  KmcPhaseClock(const KmcTrajectory& trajectory, Mode mode, double cycle_s);
  // Advances to the next cycle; false once the motion has ended (then phase() is the last and
  // fraction() 1). The first call gives phase 0 at fraction 0.
  bool Next();
  int phase() const { return phase_; }
  double fraction() const { return fraction_; }
  int cycle() const { return cycle_; }

 private:
  const KmcTrajectory* trajectory_;
  Mode mode_;
  double cycle_s_;
  int cycle_ = -1;
  int phase_ = 0;
  long stamp_cycle_ = 0;
  double fraction_ = 0.0;
  bool done_ = false;
};
const char* KmcPhaseClockName(KmcPhaseClock::Mode mode);  // "bhuman" / "continuous"

}  // namespace kickbench::kickstack
