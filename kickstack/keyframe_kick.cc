#include "kickstack/keyframe_kick.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "robot_model/toml_reader.h"
#include "text/echo.h"
#include "text/input_file.h"

namespace kickbench::kickstack {
namespace {

using robot_model::TomlTableReader;

[[noreturn]] void Fail(const std::string& message) { throw std::invalid_argument(message); }

constexpr double kMaxPhaseDuration_s = 10.0;
constexpr double kMaxKickDuration_s = 60.0;

constexpr double kMm = 1e-3;

// The file's checks beyond TomlTableReader's: names are not empty; vectors are 3 numbers in mm
// (or mm/s), returned in m (m/s).
std::string NonEmptyString(const TomlTableReader& t, const std::string& key) {
  const std::string s = t.String(key);
  if (s.empty()) t.Fail(key, "a non-empty string");
  return s;
}

Eigen::Vector3d Vector3FromMm(const TomlTableReader& t, const std::string& key) {
  const std::vector<double> v = t.Numbers(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]) * kMm;
}

}  // namespace

double KeyframeKick::duration_s() const {
  double d = 0.0;
  for (const auto& p : phases) d += p.duration_s;
  return d;
}

BezierChain KeyframeKick::KickFootCurve() const {
  std::vector<BezierKeyFrame> frames;
  for (const auto& p : phases) frames.push_back({p.duration_s, p.kick_foot_control_m, p.kick_foot_end_m});
  return BezierChain(kick_foot_start_m, kick_foot_start_velocity_m_s, frames);
}

KeyframeKick ParseKeyframeKick(std::string_view toml_text, const std::string& source) {
  const toml::table root = robot_model::ParseTomlText(std::string(toml_text), source);
  const TomlTableReader top(source, root);
  KeyframeKick kick;
  kick.name = NonEmptyString(top, "name");
  kick.kick_zero_m = Vector3FromMm(top, "kick_zero_mm");
  {
    const TomlTableReader foot = top.Table("kick_foot");
    kick.kick_foot_start_m = Vector3FromMm(foot, "start_position_mm");
    kick.kick_foot_start_velocity_m_s = Vector3FromMm(foot, "start_velocity_mm_s");
    foot.RejectUnknown();
  }
  std::set<std::string> names;
  for (const TomlTableReader& ph : top.Tables("phase")) {  // at least one
    KeyframeKickPhase p;
    p.name = NonEmptyString(ph, "name");
    if (!names.insert(p.name).second) ph.Fail("name", "a name not used by an earlier phase");
    p.duration_s = ph.PositiveNumber("duration_s");
    // A kick phase lasts tenths of a second; the bound keeps the sampled trajectory (100 samples
    // per second) small: a 12,000 s phase took minutes and gigabytes (found by fuzzing).
    if (p.duration_s > kMaxPhaseDuration_s) ph.Fail("duration_s", "a duration of at most 10 s (one kick phase)");
    const TomlTableReader foot = ph.Table("kick_foot");
    p.kick_foot_control_m = Vector3FromMm(foot, "control_point_mm");
    p.kick_foot_end_m = Vector3FromMm(foot, "end_position_mm");
    foot.RejectUnknown();
    ph.RejectUnknown();
    kick.phases.push_back(p);
  }
  top.RejectUnknown();
  if (kick.duration_s() > kMaxKickDuration_s) {
    top.Fail("phase", "phases of at most 60 s in all", text::Number(kick.duration_s()) + " s");
  }
  return kick;
}

KeyframeKick LoadKeyframeKick(const std::filesystem::path& path) {
  const std::string label = "key-frame kick " + path.string();
  return ParseKeyframeKick(text::ReadInputFile(path.string(), label, label + ": cannot open file"), path.string());
}

std::filesystem::path DefaultKeyframeKickPath() {
  return std::filesystem::path(KICKBENCH_KICKSTACK_DATA_DIR) / "keyframe_kick.toml";
}

Demonstration SampleKickFootTrajectory(const KeyframeKick& kick, double dt_s) {
  if (!(dt_s > 0)) Fail("key-frame kick: sampling interval expected > 0 s");
  const double duration = kick.duration_s();
  const long steps = std::lround(duration / dt_s);
  if (steps < 2 || std::abs(steps * dt_s - duration) > 1e-9) {
    std::ostringstream os;
    os << "key-frame kick " << kick.name << ": duration expected a whole number (>= 2) of "
       << dt_s << " s steps, got " << duration << " s";
    Fail(os.str());
  }
  const BezierChain curve = kick.KickFootCurve();
  Demonstration demo;
  demo.dt_s = dt_s;
  demo.position.resize(steps + 1, 3);
  demo.velocity.resize(steps + 1, 3);
  demo.acceleration.resize(steps + 1, 3);
  for (long k = 0; k <= steps; ++k) {
    const CurvePoint c = curve.Evaluate(k == steps ? duration : k * dt_s);
    demo.position.row(k) = c.position.transpose();
    demo.velocity.row(k) = c.velocity.transpose();
    demo.acceleration.row(k) = c.acceleration.transpose();
  }
  return demo;
}

}  // namespace kickbench::kickstack
