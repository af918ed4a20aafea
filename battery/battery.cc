#include "battery/battery.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>

#include "engine/files.h"
#include "engine/measured_data.h"
#include "engine/synth.h"
#include "harness/random.h"
#include "harness/world.h"

namespace kickbench::battery {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180.0;

DataSet DataFor(const harness::EffectInfo& e) {
  static const std::vector<std::string> kTrack = {"rolling_deceleration", "rolling_drag", "air_drag", "field_slope",
                                                  "ball_floor_friction"};
  if (e.target == harness::EffectTarget::kJoints) return DataSet::kJoints;
  if (std::find(kTrack.begin(), kTrack.end(), e.name) != kTrack.end()) return DataSet::kBall;
  return DataSet::kKicks;
}

const char* DataName(DataSet d) { return d == DataSet::kJoints ? "joints" : d == DataSet::kBall ? "ball" : "kicks"; }

// The kick suite of kick cases: the DMP kick of both legs fits, the key-frame kick holds out.
const char* kKickSuite = R"([suite]
name = "battery"
trials = 30
seed = 1
[[conditions]]
name = "dmp_left"
kick = "dmp"
leg = "left"
[[conditions]]
name = "dmp_right"
kick = "dmp"
leg = "right"
[[conditions]]
name = "keyframe_left"
kick = "keyframe"
leg = "left"
[[conditions]]
name = "keyframe_right"
kick = "keyframe"
leg = "right"
)";

}  // namespace

std::array<double, 2> BatteryRange(const harness::EffectInfo& e) {
  const harness::EffectParamInfo& p = e.params[0];
  if (p.integer) return {1, p.prior_high};
  if (p.prior_low < p.off && p.off < p.prior_high) {  // two-sided around off: the outer part
    if (p.off == 0.0) return {0.3 * p.prior_high, p.prior_high};  // with a random sign
    return {p.prior_low, p.off - 0.35 * (p.off - p.prior_low)};   // scales: the weaker side
  }
  if (p.off == p.prior_low) return {p.prior_low + 0.3 * (p.prior_high - p.prior_low), p.prior_high};
  // off inside near the low end (rolling deceleration 0.3 in [0.1, 1], friction 0.5 in [0.2, 1]):
  return {p.off + 0.3 * (p.prior_high - p.off), p.prior_high};
}

std::vector<BatteryCase> MakeBattery(int per_effect, int nulls, int outside, uint64_t seed, const std::vector<DataSet>& kinds) {
  std::vector<BatteryCase> out;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto wanted = [&](DataSet d) { return std::find(kinds.begin(), kinds.end(), d) != kinds.end(); };
  for (const harness::EffectInfo& e : harness::EffectLibrary()) {
    if (!wanted(DataFor(e))) continue;
    for (int i = 0; i < per_effect; ++i) {
      BatteryCase c;
      c.kind = CaseKind::kInLibrary;
      c.data = DataFor(e);
      c.effect = e.name;
      c.seed = harness::DeriveSeed(seed, out.size() + 1);
      const std::array<double, 2> range = BatteryRange(e);
      for (const harness::EffectParamInfo& p : e.params) c.values.push_back(p.off);
      double v = range[0] + (range[1] - range[0]) * u(rng);
      if (e.params[0].integer) v = std::round(range[0] + (range[1] - range[0]) * u(rng));
      if (e.params[0].off == 0.0 && e.params[0].prior_low < 0.0 && u(rng) < 0.5) v = -v;
      c.values[0] = v;
      if (e.name == "field_slope") c.values[1] = -180.0 + 360.0 * u(rng);
      if (e.name == "imu_bias") c.values[1] = (u(rng) < 0.5 ? -1 : 1) * (0.3 + 0.7 * u(rng)) * kDeg;
      c.name = e.name + "_" + std::to_string(i + 1);
      out.push_back(c);
    }
  }
  for (DataSet d : {DataSet::kJoints, DataSet::kBall, DataSet::kKicks}) {
    if (!wanted(d)) continue;
    for (int i = 0; i < nulls; ++i) {
      BatteryCase c;
      c.kind = CaseKind::kNull;
      c.data = d;
      c.seed = harness::DeriveSeed(seed, out.size() + 1);
      c.name = std::string("null_") + DataName(d) + "_" + std::to_string(i + 1);
      out.push_back(c);
    }
    if (d == DataSet::kKicks) continue;
    for (int i = 0; i < outside; ++i) {
      BatteryCase c;
      c.kind = CaseKind::kOutOfLibrary;
      c.data = d;
      c.disturbance = d == DataSet::kJoints ? "encoder_wobble" : "ball_wobble";
      c.seed = harness::DeriveSeed(seed, out.size() + 1);
      c.name = c.disturbance + "_" + std::to_string(i + 1);
      out.push_back(c);
    }
  }
  return out;
}

void WriteCase(const robot_model::RobotModel& model, const BatteryCase& c, const BatterySize& size, const std::string& dir,
               const engine::Executor& executor) {
  fs::create_directories(dir);
  harness::EffectList effects;
  if (c.kind == CaseKind::kInLibrary) {
    harness::EffectSetting s{c.effect, c.values, {}};
    if (harness::FindEffect(c.effect)->target == harness::EffectTarget::kJoints) s.joints = size.joints;
    effects.push_back(s);
  }
  harness::WorldConfig world;
  harness::ApplyEffects(effects, "battery truth", model, &world);
  std::mt19937_64 rng(harness::DeriveSeed(c.seed, 99));
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  std::ostringstream plan;
  plan << "# Battery case " << c.name << " (the truth is in truth.json, which the workflow does not read)\n"
       << "[workflow]\nnull_samples = " << size.null_samples << "\nseed = " << (c.seed % 100000 + 17) << "\n";
  if (!size.candidates.empty()) {
    plan << "candidates = [";
    for (size_t i = 0; i < size.candidates.size(); ++i) plan << (i ? ", \"" : "\"") << size.candidates[i] << "\"";
    plan << "]\n";
  }
  if (c.data == DataSet::kJoints) {
    const auto rad = [](std::vector<double> deg) {
      for (double& d : deg) d *= kDeg;
      return deg;
    };
    engine::JointLog fit = engine::SynthStepLog(model, world, c.seed, size.joints, rad(size.fit_heights_deg), size.hold_cycles);
    engine::JointLog hold = engine::SynthStepLog(model, world, harness::DeriveSeed(c.seed, 1), size.joints,
                                                 rad(size.holdout_heights_deg), size.hold_cycles);
    if (c.disturbance == "encoder_wobble") {  // 0.3 deg at 3 Hz on every encoder
      for (engine::JointLog* log : {&fit, &hold}) {
        const double ph = phase(rng);
        for (Eigen::Index i = 0; i < log->t.size(); ++i) log->meas.row(i).array() += 0.3 * kDeg * std::sin(2 * M_PI * 3 * log->t[i] + ph);
      }
    }
    engine::WriteFileAtomically(dir + "/steps_fit.csv", engine::JointLogCsv(fit));
    engine::WriteFileAtomically(dir + "/steps_hold.csv", engine::JointLogCsv(hold));
    plan << "[[datasets]]\nkind = \"joints\"\nfile = \"steps_fit.csv\"\n"
         << "[[datasets]]\nkind = \"joints\"\nfile = \"steps_hold.csv\"\nrole = \"holdout\"\n";
  } else if (c.data == DataSet::kBall) {
    // Rolled across the field in three directions at three speeds (fit), a fourth held out.
    const std::vector<std::array<double, 2>> launches = {{1.2, 0.0}, {2.4, 2.1}, {3.5, -2.1}, {2.0, 1.0}};
    const std::vector<std::string> names = {"track_fit_1", "track_fit_2", "track_fit_3", "track_hold"};
    for (size_t k = 0; k < launches.size(); ++k) {
      engine::BallTrackOptions o;
      o.speed_m_s = launches[k][0];
      o.heading_rad = launches[k][1];
      engine::BallTrack t = engine::SynthBallTrack(model, world, harness::DeriveSeed(c.seed, 10 + k), o);
      if (c.disturbance == "ball_wobble") {  // 8 cm at 0.7 Hz across the heading
        const double ph = phase(rng);
        for (Eigen::Index i = 0; i < t.t.size(); ++i) {
          const double w = 0.08 * std::sin(2 * M_PI * 0.7 * t.t[i] + ph);
          t.p(i, 0) += -std::sin(o.heading_rad) * w;
          t.p(i, 1) += std::cos(o.heading_rad) * w;
        }
      }
      engine::WriteFileAtomically(dir + "/" + names[k] + ".csv", engine::BallTrackCsv(t));
      plan << "[[datasets]]\nkind = \"ball\"\nfile = \"" << names[k] << ".csv\"\n" << (k == 3 ? "role = \"holdout\"\n" : "");
    }
  } else {
    engine::WriteFileAtomically(dir + "/suite.toml", kKickSuite);
    engine::Suite suite = engine::ParseSuite(kKickSuite, dir + "/suite.toml");
    suite.trials = size.kicks;
    const std::vector<engine::MeasuredKick> kicks =
        engine::SynthKicks(model, suite, effects, "battery truth", c.seed, executor);
    engine::WriteFileAtomically(dir + "/kicks.csv", engine::MeasuredKicksCsv(kicks));
    plan << "check_kicks = 20\n"
         << "[[datasets]]\nname = \"kicks_fit\"\nkind = \"kicks\"\nfile = \"kicks.csv\"\nsuite = \"suite.toml\"\n"
         << "conditions = [\"dmp_left\", \"dmp_right\"]\n"
         << "[[datasets]]\nname = \"kicks_hold\"\nkind = \"kicks\"\nfile = \"kicks.csv\"\nsuite = \"suite.toml\"\n"
         << "conditions = [\"keyframe_left\", \"keyframe_right\"]\nrole = \"holdout\"\n";
  }
  engine::WriteFileAtomically(dir + "/MEASURED.toml", plan.str());
  nlohmann::json truth = {{"case", c.name}, {"kind", c.kind == CaseKind::kInLibrary ? "in-library" : c.kind == CaseKind::kNull ? "null" : "out-of-library"},
                          {"data", DataName(c.data)}, {"seed", c.seed}, {"effect", c.effect}, {"values", c.values},
                          {"disturbance", c.disturbance}};
  engine::WriteFileAtomically(dir + "/truth.json", truth.dump(2) + "\n");
}

CaseScore RunCase(const robot_model::RobotModel& model, const BatteryCase& truth, const std::string& dir,
                  const engine::Executor& executor) {
  const engine::DiscrepancyPlan plan = engine::LoadDiscrepancyPlan(dir + "/MEASURED.toml", model);
  const engine::DiscrepancyResult r = engine::RunDiscrepancy(model, plan, executor);
  engine::WriteDiscrepancy(dir + "/out", plan, r, nlohmann::json::object());
  CaseScore s;
  s.truth = truth;
  s.verdict = r.verdict;
  s.named = r.named;
  s.rival = r.rival;
  s.separating = r.separating_measurement;
  s.simulated_kicks = r.simulated_kicks;
  s.seconds = r.seconds;
  switch (truth.kind) {
    case CaseKind::kNull: s.correct = r.verdict == engine::Verdict::kNoMissingEffect; break;
    case CaseKind::kOutOfLibrary: s.correct = r.verdict == engine::Verdict::kUnexplained || r.verdict == engine::Verdict::kNoMissingEffect; break;
    case CaseKind::kInLibrary:
      s.correct = r.verdict == engine::Verdict::kNamed && r.named == truth.effect;
      s.ambiguous_ok = r.verdict == engine::Verdict::kAmbiguous && (r.named == truth.effect || r.rival == truth.effect);
      for (const engine::CandidateFit& f : r.candidates) {
        if (f.effect != truth.effect || f.screened_out) continue;
        s.has_param = true;
        s.fitted = f.setting.values[0];
        const double t = truth.values[0];
        if (truth.effect == "field_slope") {
          s.ci = {NAN, NAN};
          s.param_ok = std::abs(s.fitted - t) <= 0.1 * std::abs(t);
        } else {
          s.ci = f.ci[0];
          s.param_ok = std::abs(s.fitted - t) <= 0.1 * std::abs(t) || (s.ci[0] <= t && t <= s.ci[1]);
        }
      }
      break;
  }
  double sum = 0;
  int n = 0;
  for (const engine::ShrinkResult& x : r.shrink) {
    if (std::isfinite(x.shrink)) sum += x.shrink, ++n;
  }
  s.shrink = n > 0 ? sum / n : NAN;
  return s;
}

std::string BatteryMarkdown(const std::vector<CaseScore>& scores) {
  std::ostringstream o;
  const auto pct = [](int a, int b) { return b == 0 ? std::string("-") : engine::Format("%.0f %%", 100.0 * a / b) + " (" + std::to_string(a) + "/" + std::to_string(b) + ")"; };
  int in = 0, in_named = 0, in_amb = 0, in_param = 0, nulls = 0, null_ok = 0, out = 0, out_ok = 0, named_ok = 0, shrink_ok = 0, kicks = 0;
  double seconds = 0;
  for (const CaseScore& s : scores) {
    kicks += s.simulated_kicks;
    seconds += s.seconds;
    switch (s.truth.kind) {
      case CaseKind::kInLibrary:
        ++in;
        in_named += s.correct;
        in_amb += s.ambiguous_ok;
        in_param += s.param_ok;
        if (s.correct) named_ok += 1, shrink_ok += std::isfinite(s.shrink) && s.shrink >= 0.5;
        break;
      case CaseKind::kNull: ++nulls, null_ok += s.correct; break;
      case CaseKind::kOutOfLibrary: ++out, out_ok += s.correct; break;
    }
  }
  o << "| measure | target | measured |\n|---|---|---|\n"
    << "| in-library: the hidden effect named | >= 95 % | " << pct(in_named, in) << " |\n"
    << "| in-library: ambiguous, the hidden effect one of the two | (allowed for confusable pairs) | " << pct(in_amb, in) << " |\n"
    << "| in-library: parameter within 10 % or inside its 95 % interval | >= 90 % | " << pct(in_param, in) << " |\n"
    << "| null: \"no missing effect\" | >= 95 % | " << pct(null_ok, nulls) << " |\n"
    << "| out-of-library: \"unexplained\" (or nothing found), not a wrong name | all | " << pct(out_ok, out) << " |\n"
    << "| named right: held-out gap shrink >= 50 % | all | " << pct(shrink_ok, named_ok) << " |\n\n"
    << "Cost: " << kicks << " simulated kicks over " << scores.size() << " cases, " << engine::Format("%.0f", seconds)
    << " s of workflow.\n\n";
  // Confusion: truth x verdict.
  std::map<std::string, std::map<std::string, int>> confusion;
  std::vector<std::string> rows;
  for (const CaseScore& s : scores) {
    const std::string row = s.truth.kind == CaseKind::kInLibrary ? s.truth.effect : s.truth.kind == CaseKind::kNull ? "(null)" : "(" + s.truth.disturbance + ")";
    std::string col;
    switch (s.verdict) {
      case engine::Verdict::kNoMissingEffect: col = "no missing effect"; break;
      case engine::Verdict::kUnexplained: col = "unexplained"; break;
      case engine::Verdict::kNamed: col = s.named == s.truth.effect ? "named right" : "named " + s.named; break;
      case engine::Verdict::kAmbiguous: col = "ambiguous " + s.named + " / " + s.rival; break;
    }
    if (!confusion.count(row)) rows.push_back(row);
    confusion[row][col] += 1;
  }
  o << "Confusion (truth: verdicts with counts):\n\n| truth | verdicts |\n|---|---|\n";
  for (const std::string& row : rows) {
    std::string cells;
    for (const auto& [col, n] : confusion[row]) cells += (cells.empty() ? "" : "; ") + col + " x" + std::to_string(n);
    o << "| " << row << " | " << cells << " |\n";
  }
  o << "\nEvery case:\n\n| case | truth | verdict | named / rival | truth value | fitted [95 %] | param ok | shrink | kicks | s |\n"
       "|---|---|---|---|---:|---|---|---:|---:|---:|\n";
  for (const CaseScore& s : scores) {
    o << "| " << s.truth.name << " | " << (s.truth.kind == CaseKind::kInLibrary ? s.truth.effect : s.truth.kind == CaseKind::kNull ? "none" : s.truth.disturbance)
      << " | " << engine::VerdictName(s.verdict) << (s.correct || s.ambiguous_ok ? "" : " (miss)") << " | " << s.named
      << (s.rival.empty() ? "" : " / " + s.rival) << " | "
      << (s.truth.kind == CaseKind::kInLibrary ? engine::Format("%.4g", s.truth.values[0]) : "") << " | "
      << (s.has_param ? engine::Format("%.4g", s.fitted) + " [" + engine::Format("%.4g", s.ci[0]) + ", " + engine::Format("%.4g", s.ci[1]) + "]" : "")
      << " | " << (s.truth.kind == CaseKind::kInLibrary ? (s.param_ok ? "yes" : "no") : "") << " | "
      << (std::isfinite(s.shrink) ? engine::Format("%.0f %%", 100 * s.shrink) : "-") << " | " << s.simulated_kicks << " | "
      << engine::Format("%.0f", s.seconds) << " |\n";
  }
  return o.str();
}

}  // namespace kickbench::battery
