#include "engine/suite.h"

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "engine/effects_file.h"
#include "engine/files.h"
#include "engine/world_settings.h"
#include "kickstack/kick_engine.h"
#include "kickstack/kmc_motion.h"
#include "robot_model/toml_reader.h"

#include "text/echo.h"

namespace kickbench::engine {
namespace {

using robot_model::TomlTableReader;

// A distribution written as { gaussian = { sd = .., mean = .. } } or { uniform = { min = ..,
// max = .. } }, in the key's unit; `to_si` converts to the SI value.
harness::Distribution ReadDistribution(const TomlTableReader& parent, const std::string& key,
                                       double (*to_si)(double)) {
  const std::string expected = "{ gaussian = { sd = .. } } or { uniform = { min = .., max = .. } }";
  if (!parent.Node(key).is_table()) parent.Fail(key, expected);
  const TomlTableReader d = parent.Table(key);
  if (d.table().size() != 1) parent.Fail(key, expected);
  if (d.Has("gaussian")) {
    const TomlTableReader g = d.Table("gaussian");
    g.RejectUnknown({"mean", "sd"});
    const double sd = g.NumberInRange("sd", 0, std::numeric_limits<double>::infinity());
    const double mean = g.Has("mean") ? g.Number("mean") : 0.0;
    return harness::Distribution::Gaussian(to_si(sd), to_si(mean));
  }
  if (d.Has("uniform")) {
    const TomlTableReader u = d.Table("uniform");
    u.RejectUnknown({"min", "max"});
    const double min = u.Number("min");
    const double max = u.Number("max");
    if (!(max >= min)) u.Fail("max", "a number >= min (" + text::Number(min) + ")");
    return harness::Distribution::Uniform(to_si(min), to_si(max));
  }
  parent.Fail(key, expected);
}

// Condition settings as read from [defaults] or one [[conditions]] entry: absent keys stay
// empty and are filled from the defaults, then from the built-in values.
struct Settings {
  std::optional<kickstack::KickType> kick;
  std::optional<robot_model::Side> leg;
  std::optional<Eigen::Vector2d> ball_offset;  // m
  std::optional<double> speed_fraction;
  std::optional<bool> trace;
  std::map<std::string, harness::Distribution> distributions;  // by suite key
  std::optional<double> worn_joint_probability;
  std::optional<bool> sensor_noise;
  std::map<std::string, std::variant<double, int, bool>> engine;  // by parameter name
  std::optional<std::string> keyframe_file;  // resolved against the suite's directory
  std::optional<std::string> kick_file;      // the .kmc file of kick = "kmc", resolved likewise
  std::optional<kickstack::KmcBalance> kmc_balance;
  std::optional<kickstack::KmcPhaseClock::Mode> kmc_clock;
  std::optional<bool> kmc_ball_kick_point;
  std::optional<std::string> demonstration_file;  // resolved likewise
  std::optional<std::string> robot;          // sidecar, resolved likewise
  std::optional<std::string> motor_model_file;  // PT2 tables, resolved likewise
  std::optional<std::string> effects;           // plant-effect overlay, resolved likewise
  // [world]: each key as WorldSettings names it.
  std::optional<std::string> actuation, solver, ball_contact, rotor_inertia;
  std::optional<double> ball_contact_stiffness_N_m, physics_step_ms;
  std::optional<int> solver_iterations;
  std::optional<bool> fast_forward;
};

const std::set<std::string> kSettingKeys = {"kick",  "leg",   "ball_offset_mm", "speed_fraction", "trace",
                                            "perturbations", "engine", "world", "keyframe_file", "robot",
                                            "motor_model_file", "demonstration_file", "effects",
                                            "kick_file", "kmc_balance", "kmc_clock", "kmc_kick_point"};

// A path in a suite, relative to the suite file's directory; it must be a readable file.
std::string SuitePath(const TomlTableReader& t, const std::string& key, const std::string& source) {
  const std::string value = t.String(key);
  std::filesystem::path path(value);
  if (path.is_relative()) path = std::filesystem::path(source).parent_path() / path;
  if (!std::filesystem::is_regular_file(path)) t.Fail(key, "a readable file (relative to the suite's directory)");
  return path.lexically_normal().string();
}

void ReadEngine(const TomlTableReader& e, Settings* s) {
  std::set<std::string> names;
  for (const kickstack::KickEngineParamField& f : kickstack::KickEngineParamFields()) {
    names.insert(f.name);
    if (!e.Has(f.name)) continue;
    if (std::holds_alternative<bool kickstack::KickEngineParams::*>(f.field)) {
      s->engine[f.name] = e.Boolean(f.name);
    } else if (std::holds_alternative<int kickstack::KickEngineParams::*>(f.field)) {
      s->engine[f.name] = static_cast<int>(e.Integer(f.name, 0, 1000));
    } else {
      s->engine[f.name] = e.NumberInRange(f.name, -1e6, 1e6);
    }
  }
  e.RejectUnknown(names);
}

void ReadWorld(const TomlTableReader& w, Settings* s) {
  w.RejectUnknown({"actuation", "solver", "ball_contact", "ball_contact_stiffness_N_m", "solver_iterations",
                   "physics_step_ms", "rotor_inertia", "fast_forward"});
  if (w.Has("fast_forward")) s->fast_forward = w.Boolean("fast_forward");
  if (w.Has("actuation")) s->actuation = w.Choice("actuation", {"dc_motor", "motor_constraint"});
  if (w.Has("solver")) s->solver = w.Choice("solver", {"pgs", "dantzig"});
  if (w.Has("ball_contact")) s->ball_contact = w.Choice("ball_contact", {"impulse", "bullet"});
  if (w.Has("rotor_inertia")) s->rotor_inertia = w.Choice("rotor_inertia", {"link", "joint"});
  if (w.Has("ball_contact_stiffness_N_m")) {
    s->ball_contact_stiffness_N_m = w.NumberInRange("ball_contact_stiffness_N_m", 0, 1e9);
  }
  if (w.Has("solver_iterations")) s->solver_iterations = static_cast<int>(w.Integer("solver_iterations", 1, 10000));
  if (w.Has("physics_step_ms")) {
    const double step = w.NumberInRange("physics_step_ms", 0.01, 10);
    if (std::abs(10.0 / step - std::round(10.0 / step)) > 1e-9) {
      w.Fail("physics_step_ms", "a step in [0.01, 10] ms dividing the 10 ms control period");
    }
    s->physics_step_ms = step;
  }
}

// The distribution-valued perturbations: suite key, conversion to SI, and the field of
// harness::Perturbations. Written as the built-in defaults are (0.005 m, 0.5 * M_PI / 180
// rad), so that a suite stating the defaults runs bit for bit the trials of `kickbench kick`.
using ToSi = double (*)(double);
struct DistributionKey {
  const char* key;
  ToSi to_si;
  harness::Distribution harness::Perturbations::*field;
};
const std::vector<DistributionKey>& DistributionKeys() {
  static const ToSi mm = [](double v) { return v / 1000; };
  static const ToSi deg = [](double v) { return v * M_PI / 180; };
  static const ToSi one = [](double v) { return v; };
  using P = harness::Perturbations;
  static const std::vector<DistributionKey> keys = {
      {"ball_placement_mm", mm, &P::ball_placement},   {"ball_perception_mm", mm, &P::ball_perception},
      {"initial_joint_deg", deg, &P::initial_joint},   {"actuator_gain", one, &P::actuator_gain},
      {"actuator_torque", one, &P::actuator_torque},   {"rolling_deceleration", one, &P::rolling_deceleration}};
  return keys;
}

Settings ReadSettings(const TomlTableReader& t, const std::string& source) {
  Settings s;
  if (t.Has("engine")) ReadEngine(t.Table("engine"), &s);
  if (t.Has("world")) ReadWorld(t.Table("world"), &s);
  if (t.Has("keyframe_file")) s.keyframe_file = SuitePath(t, "keyframe_file", source);
  if (t.Has("demonstration_file")) s.demonstration_file = SuitePath(t, "demonstration_file", source);
  if (t.Has("robot")) s.robot = SuitePath(t, "robot", source);
  if (t.Has("motor_model_file")) s.motor_model_file = SuitePath(t, "motor_model_file", source);
  if (t.Has("effects")) s.effects = SuitePath(t, "effects", source);
  if (t.Has("kick")) s.kick = ParseKickType(t.Dotted("kick"), t.Choice("kick", {"keyframe", "dmp", "kmc"}));
  if (t.Has("kick_file")) s.kick_file = SuitePath(t, "kick_file", source);
  if (t.Has("kmc_balance")) {
    s.kmc_balance = ParseKmcBalance(t.Dotted("kmc_balance"), t.Choice("kmc_balance", {"file_pid", "preview"}));
  }
  if (t.Has("kmc_kick_point")) s.kmc_ball_kick_point = t.Choice("kmc_kick_point", {"file", "ball"}) == "ball";
  if (t.Has("kmc_clock")) {
    s.kmc_clock = ParseKmcClock(t.Dotted("kmc_clock"), t.Choice("kmc_clock", {"bhuman", "continuous"}));
  }
  if (t.Has("leg")) s.leg = ParseLeg(t.Dotted("leg"), t.Choice("leg", {"left", "right"}));
  if (t.Has("ball_offset_mm")) {
    const std::vector<double> v = t.Numbers("ball_offset_mm", 2);
    if (std::fabs(v[0]) > 500 || std::fabs(v[1]) > 500) t.Fail("ball_offset_mm", "[x, y] within +-500 mm");
    s.ball_offset = Eigen::Vector2d(v[0], v[1]) * 1e-3;
  }
  if (t.Has("speed_fraction")) {
    s.speed_fraction = t.Number("speed_fraction");
    if (!(*s.speed_fraction > 0 && *s.speed_fraction <= 2)) t.Fail("speed_fraction", "a number in (0, 2]");
  }
  if (t.Has("trace")) s.trace = t.Boolean("trace");
  if (t.Has("perturbations")) {
    const TomlTableReader p = t.Table("perturbations");
    std::set<std::string> allowed = {"worn_joint_probability", "sensor_noise"};
    for (const DistributionKey& k : DistributionKeys()) {
      allowed.insert(k.key);
      if (p.Has(k.key)) s.distributions[k.key] = ReadDistribution(p, k.key, k.to_si);
    }
    p.RejectUnknown(allowed);
    if (p.Has("worn_joint_probability")) s.worn_joint_probability = p.NumberInRange("worn_joint_probability", 0, 1);
    if (p.Has("sensor_noise")) s.sensor_noise = p.Boolean("sensor_noise");
  }
  return s;
}

template <typename T>
T Pick(const std::optional<T>& own, const std::optional<T>& fallback, const T& builtin) {
  return own ? *own : fallback ? *fallback : builtin;
}

kickstack::KickEngineParams ResolveEngine(const Settings& own, const Settings& defaults) {
  kickstack::KickEngineParams p;
  std::map<std::string, std::variant<double, int, bool>> values = defaults.engine;
  for (const auto& [name, v] : own.engine) values[name] = v;
  for (const kickstack::KickEngineParamField& f : kickstack::KickEngineParamFields()) {
    const auto it = values.find(f.name);
    if (it == values.end()) continue;
    std::visit([&](auto member) { p.*member = std::get<std::remove_reference_t<decltype(p.*member)>>(it->second); },
               f.field);
  }
  return p;
}

harness::WorldConfig ResolveWorldSettings(const Settings& own, const Settings& defaults) {
  WorldSettings w;
  w.actuation = Pick(own.actuation, defaults.actuation, w.actuation);
  w.solver = Pick(own.solver, defaults.solver, w.solver);
  w.ball_contact = Pick(own.ball_contact, defaults.ball_contact, w.ball_contact);
  w.rotor_inertia = Pick(own.rotor_inertia, defaults.rotor_inertia, w.rotor_inertia);
  w.ball_contact_stiffness_N_m = Pick(own.ball_contact_stiffness_N_m, defaults.ball_contact_stiffness_N_m,
                                      w.ball_contact_stiffness_N_m);
  w.solver_iterations = Pick(own.solver_iterations, defaults.solver_iterations, w.solver_iterations);
  w.physics_step_ms = Pick(own.physics_step_ms, defaults.physics_step_ms, w.physics_step_ms);
  w.fast_forward = Pick(own.fast_forward, defaults.fast_forward, w.fast_forward);
  return ResolveWorld(w, [](const std::string& key) { return "world." + key; });  // checked when read
}

harness::Perturbations ResolvePerturbations(const Settings& own, const Settings& defaults) {
  harness::Perturbations p;  // the built-in defaults
  for (const DistributionKey& k : DistributionKeys()) {
    if (auto it = own.distributions.find(k.key); it != own.distributions.end()) {
      p.*k.field = it->second;
    } else if (auto d = defaults.distributions.find(k.key); d != defaults.distributions.end()) {
      p.*k.field = d->second;
    }
  }
  p.worn_joint_probability = Pick(own.worn_joint_probability, defaults.worn_joint_probability,
                                  p.worn_joint_probability);
  p.sensor_noise = Pick(own.sensor_noise, defaults.sensor_noise, p.sensor_noise);
  return p;
}

ReferenceValues ReadReference(const TomlTableReader& r) {
  r.RejectUnknown({"avg_distance_m", "avg_angular_deviation_deg", "avg_ball_location_cm", "royston_h",
                   "royston_p", "normal"});
  ReferenceValues v;
  if (r.Has("avg_distance_m")) v.avg_distance_m = r.NumberInRange("avg_distance_m", 0, 1e3);
  if (r.Has("avg_angular_deviation_deg")) {
    v.avg_angular_deviation_deg = r.NumberInRange("avg_angular_deviation_deg", 0, 180);
  }
  if (r.Has("avg_ball_location_cm")) {
    const std::vector<double> l = r.Numbers("avg_ball_location_cm", 2);
    v.avg_ball_location_cm = Eigen::Vector2d(l[0], l[1]);
  }
  if (r.Has("royston_h")) v.royston_h = r.NumberInRange("royston_h", 0, 1e9);
  if (r.Has("royston_p")) v.royston_p = r.NumberInRange("royston_p", 0, 1);
  if (r.Has("normal")) v.normal = r.Boolean("normal");
  return v;
}

void CheckName(const TomlTableReader& t, const std::string& key, const std::string& value) {
  if (!IsValidConditionName(value)) {
    t.Fail(key, "a name of 1-64 letters, digits, '_' or '-' (it names a directory)");
  }
}

}  // namespace

Suite ParseSuite(const std::string& text, const std::string& source) {
  const toml::table root = robot_model::ParseTomlText(text, source);
  const TomlTableReader top(source, root);
  top.RejectUnknown({"suite", "defaults", "conditions", "comparisons"});

  Suite suite;
  suite.path = source;
  suite.hash = ContentHash(text);

  const TomlTableReader head = top.Table("suite");
  head.RejectUnknown({"name", "title", "trials", "seed", "reference", "mirror_symmetric_robot"});
  suite.name = head.String("name");
  CheckName(head, "name", suite.name);
  suite.title = head.Has("title") ? head.String("title") : suite.name;
  suite.reference = head.Has("reference") ? head.String("reference") : "";
  suite.trials = static_cast<int>(head.Integer("trials", 1, 100000));
  suite.seed = static_cast<uint64_t>(head.Integer("seed", 0, INT64_MAX));
  if (head.Has("mirror_symmetric_robot")) suite.mirror_symmetric_robot = head.Boolean("mirror_symmetric_robot");

  Settings defaults;
  if (top.Has("defaults")) {
    const TomlTableReader d = top.Table("defaults");
    d.RejectUnknown(kSettingKeys);
    defaults = ReadSettings(d, source);
  }

  std::set<std::string> names;
  for (const TomlTableReader& c : top.Tables("conditions")) {
    std::set<std::string> allowed = kSettingKeys;
    allowed.insert({"name", "label", "reference", "mirror_of", "seeds_of"});
    c.RejectUnknown(allowed);
    SuiteCondition sc;
    sc.condition.name = c.String("name");
    CheckName(c, "name", sc.condition.name);
    if (!names.insert(sc.condition.name).second) c.Fail("name", "a name not used by another condition");
    sc.label = c.Has("label") ? c.String("label") : sc.condition.name;
    const Settings own = ReadSettings(c, source);
    if (!own.kick && !defaults.kick) c.Fail("kick", "\"keyframe\", \"dmp\" or \"kmc\" (here or in [defaults])");
    if (!own.leg && !defaults.leg) c.Fail("leg", "\"left\" or \"right\" (here or in [defaults])");
    sc.condition.kick = Pick(own.kick, defaults.kick, kickstack::KickType::kDmp);
    sc.condition.leg = Pick(own.leg, defaults.leg, robot_model::Side::kLeft);
    sc.condition.ball_offset = Pick(own.ball_offset, defaults.ball_offset, Eigen::Vector2d::Zero().eval());
    sc.condition.speed_fraction = Pick(own.speed_fraction, defaults.speed_fraction, 1.0);
    sc.condition.perturbations = ResolvePerturbations(own, defaults);
    sc.condition.engine = ResolveEngine(own, defaults);
    sc.condition.world = ResolveWorldSettings(own, defaults);
    sc.condition.keyframe_file = Pick(own.keyframe_file, defaults.keyframe_file, std::string());
    sc.condition.kick_file = Pick(own.kick_file, defaults.kick_file, std::string());
    sc.condition.kmc.balance = Pick(own.kmc_balance, defaults.kmc_balance, kickstack::KmcBalance::kFilePid);
    sc.condition.kmc.clock = Pick(own.kmc_clock, defaults.kmc_clock, kickstack::KmcPhaseClock::Mode::kBHuman);
    sc.condition.kmc.ball_kick_point = Pick(own.kmc_ball_kick_point, defaults.kmc_ball_kick_point, false);
    if (sc.condition.kick == kickstack::KickType::kKmc) {
      if (sc.condition.kick_file.empty()) c.Fail("kick_file", "a .kmc file for kick \"kmc\" (here or in [defaults])");
      kickstack::LoadKmc(sc.condition.kick_file);  // the file's own one-line errors, before anything runs
    } else if (own.kick_file || own.kmc_balance || own.kmc_clock || own.kmc_ball_kick_point) {
      c.Fail(own.kick_file ? "kick_file" : own.kmc_balance ? "kmc_balance" : own.kmc_clock ? "kmc_clock" : "kmc_kick_point",
             "no .kmc setting for kick \"" +
             std::string(kickstack::KickTypeName(sc.condition.kick)) + "\" (they are for kick \"kmc\")", "one");
    }
    sc.condition.demonstration_file = Pick(own.demonstration_file, defaults.demonstration_file, std::string());
    sc.condition.robot_sidecar = Pick(own.robot, defaults.robot, std::string());
    sc.condition.motor_model_file = Pick(own.motor_model_file, defaults.motor_model_file, std::string());
    sc.condition.effects_file = Pick(own.effects, defaults.effects, std::string());
    if (!sc.condition.effects_file.empty()) sc.condition.effects = LoadEffectsFile(sc.condition.effects_file);
    sc.trace = Pick(own.trace, defaults.trace, false);
    if (c.Has("reference")) sc.reference = ReadReference(c.Table("reference"));
    if (c.Has("mirror_of")) {
      const std::string& of = sc.condition.mirror_of = c.String("mirror_of");
      const auto it = std::find_if(suite.conditions.begin(), suite.conditions.end(),
                                   [&](const SuiteCondition& o) { return o.condition.name == of; });
      if (it == suite.conditions.end() || it->condition.leg == sc.condition.leg || !it->condition.mirror_of.empty()) {
        c.Fail("mirror_of", "the name of an earlier condition of the other leg that is not itself a mirror");
      }
    }
    if (c.Has("seeds_of")) {
      const std::string& of = sc.condition.seeds_of = c.String("seeds_of");
      const auto it = std::find_if(suite.conditions.begin(), suite.conditions.end(),
                                   [&](const SuiteCondition& o) { return o.condition.name == of; });
      if (it == suite.conditions.end() || !it->condition.seeds_of.empty() || !sc.condition.mirror_of.empty()) {
        c.Fail("seeds_of", "the name of an earlier condition that does not borrow seeds itself (and no mirror_of here)");
      }
    }
    suite.conditions.push_back(sc);
  }

  if (top.Has("comparisons")) {
    for (const TomlTableReader& c : top.Tables("comparisons")) {
      c.RejectUnknown({"less", "greater", "metric", "alpha"});
      SuiteComparison cmp;
      cmp.less = c.String("less");
      cmp.greater = c.String("greater");
      for (const std::string& key : {std::string("less"), std::string("greater")}) {
        if (!names.count(key == "less" ? cmp.less : cmp.greater)) c.Fail(key, "the name of a condition of this suite");
      }
      if (cmp.less == cmp.greater) c.Fail("greater", "another condition than less ('" + cmp.less + "')");
      if (c.Has("metric")) cmp.metric = c.Choice("metric", {"distance_m", "angle_deg"});
      if (c.Has("alpha")) {
        cmp.alpha = c.Number("alpha");
        if (!(cmp.alpha > 0 && cmp.alpha < 1)) c.Fail("alpha", "a number in (0, 1)");
      }
      suite.comparisons.push_back(cmp);
    }
  }
  return suite;
}

Suite LoadSuite(const std::string& path) { return ParseSuite(ReadFileOrThrow(path, "suite"), path); }

}  // namespace kickbench::engine
