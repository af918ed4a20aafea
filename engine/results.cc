#include "engine/results.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <variant>

#include "engine/effects_file.h"
#include "engine/files.h"
#include "engine/world_settings.h"
#include "plotting/figure.h"
#include "stats/kick_statistics.h"
#include "stats/proportion.h"

namespace kickbench::engine {

namespace {

// The ball's start and rest positions of every kick (the paper's Fig. 7), cm, W frame.
void WriteRestPositionFigure(const std::string& name, const std::vector<harness::TrialOutcome>& outcomes,
                             const std::string& dir) {
  plotting::Figure f;
  f.title = "ball rest positions, " + name + " (" + std::to_string(outcomes.size()) + " kicks)";
  f.x_label = "lateral y [cm] (left +)";
  f.y_label = "forward x [cm]";
  f.x_column = "y_cm";
  f.y_column = "x_cm";
  f.equal_aspect = true;
  f.x_range = std::array<double, 2>{-150.0, 150.0};
  std::vector<double> sx, sy, rx, ry;
  for (const auto& t : outcomes) {
    sx.push_back(t.p_WBallStart.y() * 100);
    sy.push_back(t.p_WBallStart.x() * 100);
    rx.push_back(t.p_WBallRest.y() * 100);
    ry.push_back(t.p_WBallRest.x() * 100);
  }
  plotting::Series& start = f.AddScatter("ball start", sx, sy);
  start.point_type = 1;
  start.color = "red";
  f.AddScatter("rest position", rx, ry).color = "#1f77b4";
  plotting::WriteFigure(f, std::filesystem::path(dir) / "rest_positions");
}

nlohmann::json Summary(const stats::SampleSummary& s, double scale = 1.0) {
  return {{"mean", s.mean * scale}, {"sd", s.sd * scale},
          {"ci95_low", s.ci_low * scale}, {"ci95_high", s.ci_high * scale}};
}

}  // namespace

nlohmann::json VariantJson(const KickCondition& c) {
  nlohmann::json engine = nlohmann::json::object();
  const kickstack::KickEngineParams defaults;
  for (const kickstack::KickEngineParamField& f : kickstack::KickEngineParamFields()) {
    std::visit([&](auto member) {
      if (c.engine.*member != defaults.*member) engine[f.name] = c.engine.*member;
    }, f.field);
  }
  nlohmann::json j = {{"engine", engine}, {"world", WorldContext(c.world)}};
  if (!c.keyframe_file.empty()) j["keyframe_file"] = c.keyframe_file;
  if (c.kick == kickstack::KickType::kKmc) {
    // The .kmc kick's file and how it was played (docs/kmc.md): the balance (the file's own PID
    // gains as B-Human runs them, or the project's preview controller) and the phase clock.
    j["kmc"] = {{"kick_file", c.kick_file},
                {"balance", kickstack::KmcBalanceName(c.kmc.balance)},
                {"clock", kickstack::KmcPhaseClockName(c.kmc.clock)},
                {"kick_point", c.kmc.ball_kick_point ? "ball" : "file"}};
  }
  if (!c.demonstration_file.empty()) j["demonstration_file"] = c.demonstration_file;
  if (!c.robot_sidecar.empty()) j["robot"] = c.robot_sidecar;
  if (!c.motor_model_file.empty()) j["motor_model_file"] = c.motor_model_file;
  if (!c.effects_file.empty()) j["effects"] = {{"file", c.effects_file}, {"effects", EffectsJson(c.effects)}};
  return j;
}

nlohmann::json SummarizeCondition(const KickCondition& c, const std::vector<harness::TrialOutcome>& outcomes) {
  // Diverged trials are counted and described, but their positions are meaningless: the
  // statistics are over the others.
  nlohmann::json divergences = nlohmann::json::array();
  for (const harness::TrialOutcome& o : outcomes) {
    if (o.status == harness::TrialStatus::kDiverged) divergences.push_back({{"trial", o.index}, {"diagnostic", o.divergence}});
  }
  const int n = static_cast<int>(outcomes.size()) - static_cast<int>(divergences.size());
  Eigen::MatrixXd start(n, 2), rest(n, 2);
  std::map<std::string, int> statuses;
  int falls = 0;
  double contact_speed = 0;
  int contacts = 0;
  for (int k = 0, i = 0; k < static_cast<int>(outcomes.size()); ++k) {
    ++statuses[harness::TrialStatusName(outcomes[k].status)];
    if (outcomes[k].status == harness::TrialStatus::kDiverged) continue;
    start.row(i) = outcomes[k].p_WBallStart.transpose();
    rest.row(i++) = outcomes[k].p_WBallRest.transpose();
  }
  for (int i = 0; i < static_cast<int>(outcomes.size()); ++i) {
    if (outcomes[i].status == harness::TrialStatus::kDiverged) continue;
    falls += outcomes[i].fell;
    if (outcomes[i].contact_time_s >= 0) {
      contact_speed += outcomes[i].contact_link_speed_m_s;
      ++contacts;
    }
  }
  nlohmann::json j;
  j["condition"] = c.name;
  j["kick"] = kickstack::KickTypeName(c.kick);
  j["leg"] = robot_model::SideName(c.leg);
  j["ball_offset_mm"] = {c.ball_offset.x() * 1e3, c.ball_offset.y() * 1e3};
  j["speed_fraction"] = c.speed_fraction;
  j["variant"] = VariantJson(c);
  j["kicks"] = n;
  j["falls"] = falls;
  if (!divergences.empty()) {
    j["diverged"] = static_cast<int>(divergences.size());
    j["divergences"] = divergences;
  }
  const stats::ProportionInterval fall_rate = stats::ClopperPearson(falls, n);
  j["fall_rate"] = {{"rate", fall_rate.rate},
                    {"ci95", {fall_rate.lower, fall_rate.upper}},
                    {"interval", "Clopper-Pearson"}};
  j["statuses"] = statuses;
  j["mean_contact_speed_m_s"] = contacts > 0 ? contact_speed / contacts : 0.0;
  if (n >= 2) {
    const stats::KickStatistics s = stats::ComputeKickStatistics(start, rest);
    j["avg_distance_m"] = s.distance_m.mean;
    j["distance_m"] = Summary(s.distance_m);
    j["avg_angular_deviation_deg"] = s.angular_deviation_deg.mean;
    j["angular_deviation_deg"] = Summary(s.angular_deviation_deg);
    j["avg_ball_location_cm"] = {s.lateral_m.mean * 100, s.forward_m.mean * 100};
    j["lateral_cm"] = Summary(s.lateral_m, 100);
    j["forward_cm"] = Summary(s.forward_m, 100);
    if (s.royston) {
      j["royston_h"] = s.royston->h;
      j["royston_p"] = s.royston->p_value;
      j["normal"] = s.normally_distributed;
    } else {
      j["royston_h"] = nullptr;
      j["royston_p"] = nullptr;
      j["royston_unavailable"] = s.royston_unavailable;
    }
  }
  return j;
}


std::string ThroughputNote(const std::vector<harness::TrialOutcome>& outcomes, double wall_s) {
  double simulated = 0;
  for (const auto& o : outcomes) simulated += o.sim_time_s;
  char buf[128];
  std::snprintf(buf, sizeof buf, "%zu kicks in %.1f s of wall time: %.2f kicks/s, real-time factor %.1f",
                outcomes.size(), wall_s, static_cast<double>(outcomes.size()) / wall_s, simulated / wall_s);
  return buf;
}

nlohmann::json WriteConditionResults(const std::string& dir, const KickCondition& c,
                                     const std::vector<harness::TrialOutcome>& outcomes,
                                     const nlohmann::json& context) {
  const std::string csv = harness::TrialsCsv(outcomes);
  const nlohmann::json summary = SummarizeCondition(c, outcomes);
  const nlohmann::json doc = {{"context", context}, {"conditions", {summary}}};
  WriteFileAtomically(dir + "/trials.csv", csv);
  WriteFileAtomically(dir + "/summary.json", doc.dump(2) + "\n");
  WriteRestPositionFigure(c.name, outcomes, dir);
  return summary;
}

std::string ConditionTable(const std::vector<nlohmann::json>& summaries) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-16s %5s %5s %9s %9s %18s %8s %9s %6s\n", "condition", "kicks", "falls", "dist_m",
                "angle_deg", "location_cm", "H", "p", "normal");
  out += line;
  std::string notes;
  for (const auto& s : summaries) {
    const bool has_h = s.contains("royston_h") && !s["royston_h"].is_null();
    // Statistics need two kicks: with fewer the cells say so ("-") instead of printing zeros.
    const auto cell = [&](const char* key, const char* format, int index = -1) {
      if (!s.contains(key) || s[key].is_null()) return std::string("-");
      return Format(format, index < 0 ? s[key].get<double>() : s[key][index].get<double>());
    };
    std::snprintf(line, sizeof line, "%-16s %5d %5d %9s %9s (%7s, %7s) %8s %9s %6s\n",
                  s["condition"].get<std::string>().c_str(), s["kicks"].get<int>(), s["falls"].get<int>(),
                  cell("avg_distance_m", "%.2f").c_str(), cell("avg_angular_deviation_deg", "%.2f").c_str(),
                  cell("avg_ball_location_cm", "%.2f", 0).c_str(), cell("avg_ball_location_cm", "%.2f", 1).c_str(),
                  has_h ? Format("%.3f", s["royston_h"].get<double>()).c_str() : "-",
                  has_h ? Format("%.3g", s["royston_p"].get<double>()).c_str() : "-",
                  has_h ? (s["normal"].get<bool>() ? "yes" : "no") : "-");
    out += line;
    if (s.contains("diverged")) {
      notes += s["condition"].get<std::string>() + ": " + std::to_string(s["diverged"].get<int>()) +
               " diverged trial(s), not in the statistics; first: trial " +
               std::to_string(s["divergences"][0]["trial"].get<int>()) + ", " +
               s["divergences"][0]["diagnostic"].get<std::string>() + "\n";
    }
  }
  return out + notes;
}

}  // namespace kickbench::engine
