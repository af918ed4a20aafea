#include "engine/condition.h"

#include <optional>
#include <regex>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "engine/demonstration_file.h"
#include "engine/effects_file.h"
#include "kickstack/keyframe_kick.h"
#include "robot_model/pt2_parameters_io.h"
#include "text/echo.h"

namespace kickbench::engine {

bool IsValidConditionName(const std::string& name) {
  static const std::regex kName("[A-Za-z0-9_-]{1,64}");
  return std::regex_match(name, kName);
}

void SetEngineParam(const std::string& option, const std::string& assignment, kickstack::KickEngineParams* params) {
  const size_t eq = assignment.find('=');
  const std::string name = assignment.substr(0, eq), value = eq == std::string::npos ? "" : assignment.substr(eq + 1);
  std::string known;
  for (const kickstack::KickEngineParamField& f : kickstack::KickEngineParamFields()) {
    known += (known.empty() ? "" : ", ") + std::string(f.name);
    if (name != f.name) continue;
    const auto fail = [&](const char* expected) {
      throw std::invalid_argument("option " + option + ": " + name + ": expected " + expected + ", got " + text::Quote(value));
    };
    std::visit([&](auto member) {
      using T = std::remove_reference_t<decltype(params->*member)>;
      if constexpr (std::is_same_v<T, bool>) {
        if (value != "true" && value != "false") fail("true or false");
        params->*member = value == "true";
      } else {
        T parsed{};
        size_t used = 0;
        try {
          if constexpr (std::is_same_v<T, int>) {
            parsed = std::stoi(value, &used);
          } else {
            parsed = std::stod(value, &used);
          }
        } catch (const std::logic_error&) {  // no number, or out of range
          used = 0;
        }
        if (used == 0 || used != value.size()) fail(std::is_same_v<T, int> ? "a whole number" : "a number");
        params->*member = parsed;
      }
    }, f.field);
    return;
  }
  throw std::invalid_argument("option " + option + ": expected NAME=VALUE with NAME one of " + known + ", got '" +
                              assignment + "'");
}

kickstack::KickType ParseKickType(const std::string& option, const std::string& value) {
  if (value == "dmp") return kickstack::KickType::kDmp;
  if (value == "keyframe") return kickstack::KickType::kKeyframe;
  if (value == "kmc") return kickstack::KickType::kKmc;
  throw std::invalid_argument(option + ": expected keyframe, dmp or kmc, got " + text::Quote(value));
}

kickstack::KmcBalance ParseKmcBalance(const std::string& option, const std::string& value) {
  if (value == "file_pid") return kickstack::KmcBalance::kFilePid;
  if (value == "preview") return kickstack::KmcBalance::kPreview;
  throw std::invalid_argument(option + ": expected file_pid or preview, got " + text::Quote(value));
}

kickstack::KmcPhaseClock::Mode ParseKmcClock(const std::string& option, const std::string& value) {
  if (value == "bhuman") return kickstack::KmcPhaseClock::Mode::kBHuman;
  if (value == "continuous") return kickstack::KmcPhaseClock::Mode::kContinuous;
  throw std::invalid_argument(option + ": expected bhuman or continuous, got " + text::Quote(value));
}

void CheckKickFile(const KickCondition& c, const std::string& where) {
  if (c.kick == kickstack::KickType::kKmc) {
    if (c.kick_file.empty()) throw std::invalid_argument(where + ": kick kmc expects a kick file (.kmc), got none");
    kickstack::LoadKmc(c.kick_file);  // its own one-line errors
  } else if (!c.kick_file.empty()) {
    throw std::invalid_argument(where + ": a kick file is for kick kmc, got kick " +
                                std::string(kickstack::KickTypeName(c.kick)));
  }
}

robot_model::Side ParseLeg(const std::string& option, const std::string& value) {
  if (value == "left") return robot_model::Side::kLeft;
  if (value == "right") return robot_model::Side::kRight;
  throw std::invalid_argument(option + ": expected left or right, got " + text::Quote(value));
}

KickSetup::KickSetup(const robot_model::RobotModel& model)
    : model_(model),
      resources_(kickstack::KickEngineResources::Create(
          model, kickstack::LoadKeyframeKick(kickstack::DefaultKeyframeKickPath()))) {}

std::shared_ptr<const kickstack::KickEngineResources> KickSetup::Resources(const KickCondition& c) const {
  if (c.keyframe_file.empty() && c.demonstration_file.empty() && c.motor_model_file.empty() &&
      c.engine == kickstack::KickEngineParams{}) {
    return resources_;
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const Variant& v : variants_) {
    if (v.engine == c.engine && v.keyframe_file == c.keyframe_file && v.demonstration_file == c.demonstration_file &&
        v.motor_model_file == c.motor_model_file) {
      return v.resources;
    }
  }
  const std::string file = c.keyframe_file.empty() ? kickstack::DefaultKeyframeKickPath().string() : c.keyframe_file;
  kickstack::ZmpEstimatorParams estimator = kickstack::SimulatedRobotZmpEstimatorParams(model_);
  if (!c.motor_model_file.empty()) {
    const robot_model::Pt2ParameterSet set = robot_model::ReadPt2Toml(c.motor_model_file);
    estimator.motor = robot_model::ToLegPt2Parameters(set, c.motor_model_file);
    estimator.discretisation = set.discretisation;
  }
  std::optional<kickstack::Demonstration> demonstration;
  if (!c.demonstration_file.empty()) demonstration = ReadDemonstrationCsv(c.demonstration_file);
  variants_.push_back({c.engine, c.keyframe_file, c.demonstration_file, c.motor_model_file,
                       kickstack::KickEngineResources::Create(model_, kickstack::LoadKeyframeKick(file), c.engine,
                                                              &estimator,
                                                              demonstration ? &*demonstration : nullptr)});
  return variants_.back().resources;
}

std::shared_ptr<const kickstack::KmcKickResources> KickSetup::KmcResources(const KickCondition& c) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const KmcVariant& v : kmc_variants_) {
    if (v.file == c.kick_file && v.params == c.kmc) return v.resources;
  }
  kmc_variants_.push_back({c.kick_file, c.kmc,
                           kickstack::KmcKickResources::Create(model_, kickstack::LoadKmc(c.kick_file), c.kmc)});
  return kmc_variants_.back().resources;
}

namespace {

harness::TrialSpec MakeSpec(const Eigen::Vector2d& p_WBallNominal, const KickCondition& c,
                            const harness::WorldConfig& world, uint64_t suite_seed, int index) {
  harness::TrialSpec s;
  s.condition = c.name;
  s.index = index;
  const std::string& seed_name = !c.mirror_of.empty() ? c.mirror_of : (!c.seeds_of.empty() ? c.seeds_of : c.name);
  s.seed = harness::TrialSeed(suite_seed, seed_name, index);
  s.mirrored = !c.mirror_of.empty();
  s.p_WBall = p_WBallNominal + c.ball_offset;
  s.kick_direction = 0.0;
  s.perturbations = c.perturbations;
  s.world = world;
  return s;
}

}  // namespace

KickCondition WithExtraEffects(KickCondition c, const harness::EffectList& extra, const std::string& extra_source) {
  if (extra.empty()) return c;
  c.effects.insert(c.effects.end(), extra.begin(), extra.end());
  c.effects_file = c.effects_file.empty() ? extra_source : c.effects_file + " + " + extra_source;
  return c;
}

harness::WorldConfig ConditionWorld(const KickCondition& c, const robot_model::RobotModel& model) {
  harness::WorldConfig world = c.world;
  if (!c.effects.empty()) harness::ApplyEffects(c.effects, c.effects_file.empty() ? "effects" : c.effects_file, model, &world);
  return world;
}

Eigen::Vector2d KickSetup::NominalBall(const KickCondition& c) const {
  if (c.kick == kickstack::KickType::kKmc) return kickstack::KmcNominalBall(*KmcResources(c), c.leg);
  return Resources(c)->NominalBall(c.leg);
}

harness::TrialSpec KickSetup::Spec(const KickCondition& c, uint64_t suite_seed, int index) const {
  return MakeSpec(NominalBall(c), c, ConditionWorld(c, model_), suite_seed, index);
}

std::vector<harness::TrialSpec> KickSetup::Specs(const KickCondition& c, uint64_t suite_seed, int trials) const {
  const Eigen::Vector2d ball = NominalBall(c);
  std::vector<harness::TrialSpec> specs;
  const harness::WorldConfig world = ConditionWorld(c, model_);
  for (int i = 0; i < trials; ++i) specs.push_back(MakeSpec(ball, c, world, suite_seed, i));
  return specs;
}

harness::ControllerFactory KickSetup::Factory(const KickCondition& c) const {
  if (c.kick == kickstack::KickType::kKmc) {
    auto kmc = KmcResources(c);
    return [kmc, leg = c.leg](const robot_model::RobotModel&, const harness::TrialSpec&,
                              const harness::TrialContext& context) {
      return std::make_unique<kickstack::KmcKick>(kmc, leg, context.p_WBall_perceived);
    };
  }
  auto resources = Resources(c);
  return [resources, c](const robot_model::RobotModel&, const harness::TrialSpec&,
                        const harness::TrialContext& context) {
    kickstack::KickRequest r;
    r.type = c.kick;
    r.kick_leg = c.leg;
    r.p_WBall = context.p_WBall_perceived;
    r.speed_fraction = c.speed_fraction;
    return std::make_unique<kickstack::KickEngine>(resources, r);
  };
}

std::vector<harness::TrialOutcome> RunCondition(const robot_model::RobotModel& model, const KickSetup& setup,
                                                const KickCondition& c, int trials, uint64_t suite_seed,
                                                const Executor& executor, const Progress& progress) {
  return executor.Run(model, setup.Specs(c, suite_seed, trials), setup.Factory(c), progress);
}

}  // namespace kickbench::engine
