#include "engine/report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/files.h"
#include "engine/results.h"
#include "engine/world_settings.h"
#include "stats/reported_statistics.h"
#include "stats/welch.h"

namespace kickbench::engine {
namespace {

// A p-value: 3 significant digits.
std::string P(double p) { return Format("%.3g", p); }

// Falls as n/N with the 95 % Clopper-Pearson interval of the rate, in percent.
std::string FallCell(const nlohmann::json& s) {
  const auto& ci = s["fall_rate"]["ci95"];
  return std::to_string(s["falls"].get<int>()) + "/" + std::to_string(s["kicks"].get<int>()) + " (" +
         Format("%.1f", 100 * ci[0].get<double>()) + "-" + Format("%.1f", 100 * ci[1].get<double>()) + " %)";
}

std::string Location(double lateral, double forward) {
  return "(" + Format("%.2f", lateral) + ", " + Format("%.2f", forward) + ")";
}

}  // namespace

nlohmann::json RunComparison(const SuiteComparison& cmp, const ConditionSamples& less,
                             const ConditionSamples& greater) {
  const bool distance = cmp.metric == "distance_m";
  const stats::WelchResult r = stats::WelchTTest(distance ? less.distance_m : less.angle_deg,
                                                 distance ? greater.distance_m : greater.angle_deg,
                                                 stats::Alternative::kLess);
  return {{"less", cmp.less},       {"greater", cmp.greater}, {"metric", cmp.metric},
          {"mean_less", r.mean_a},  {"mean_greater", r.mean_b}, {"t", r.t},
          {"df", r.df},             {"p_value", r.p_value},    {"alpha", cmp.alpha},
          {"significant", r.p_value < cmp.alpha}};
}

std::string SuiteTableMarkdown(const Suite& suite, const std::vector<nlohmann::json>& summaries,
                               const std::vector<nlohmann::json>& comparisons) {
  std::ostringstream md;
  md << "## " << suite.title << "\n\n";
  md << suite.trials << " kicks per condition, seed " << suite.seed << ", suite `" << suite.path << "` (hash "
     << suite.hash << "). Ours: the simulated NAO";
  if (!suite.reference.empty()) md << "; reference: " << suite.reference;
  md << ". Ball location: mean rest position relative to the ball start in cm, (lateral, forward); "
        "normal: Royston p >= 0.05; falls: n/N with the 95 % Clopper-Pearson interval of the rate.\n\n";
  md << "| condition | | kicks | falls | avg. distance | avg. angular deviation | avg. ball location (cm) "
        "| Royston H | p | normal |\n";
  md << "|---|---|---:|---:|---:|---:|---|---:|---:|---|\n";
  std::vector<std::string> flags;
  auto flag = [&flags](const std::string& text) {
    flags.push_back(text);
    return " (" + std::to_string(flags.size()) + ")";
  };
  for (size_t i = 0; i < suite.conditions.size(); ++i) {
    const SuiteCondition& c = suite.conditions[i];
    const nlohmann::json& s = summaries[i];
    const std::string name = c.label == c.condition.name ? "`" + c.condition.name + "`"
                                                         : c.label + " `" + c.condition.name + "`";
    md << "| " << name << " | ours | " << s["kicks"].get<int>() << " | " << FallCell(s) << " | ";
    if (s.contains("avg_distance_m")) {
      md << Format("%.2f m", s["avg_distance_m"].get<double>()) << " | "
         << Format("%.2f deg", s["avg_angular_deviation_deg"].get<double>()) << " | "
         << Location(s["avg_ball_location_cm"][0].get<double>(), s["avg_ball_location_cm"][1].get<double>())
         << " | ";
      if (!s["royston_h"].is_null()) {
        md << Format("%.3g", s["royston_h"].get<double>()) << " | " << P(s["royston_p"].get<double>()) << " | "
           << (s["normal"].get<bool>() ? "yes" : "no") << " |\n";
      } else {
        md << "- | - | - |\n";
      }
    } else {
      md << "- | - | - | - | - | - |\n";
    }
    if (!c.reference) continue;
    const ReferenceValues& r = *c.reference;
    auto opt = [](const auto& v, const std::string& text) { return v ? text : std::string("-"); };
    std::string distance = opt(r.avg_distance_m, r.avg_distance_m ? Format("%g m", *r.avg_distance_m) : "");
    if (r.avg_distance_m && r.avg_ball_location_cm && r.avg_angular_deviation_deg &&
        !stats::DistanceFitsLocation(*r.avg_distance_m * 100, r.avg_ball_location_cm->y(),
                                     *r.avg_angular_deviation_deg)) {
      distance += flag(c.condition.name + ", reference: the average distance " + Format("%g m", *r.avg_distance_m) +
                       " does not fit its own average location: " +
                       Format("%g cm", r.avg_ball_location_cm->y()) + " forward at " +
                       Format("%g deg", *r.avg_angular_deviation_deg) + " mean deviation implies about " +
                       Format("%.2f m", stats::ImpliedDistance(r.avg_ball_location_cm->y(),
                                                               *r.avg_angular_deviation_deg) / 100) + ".");
    }
    std::string p = opt(r.royston_p, r.royston_p ? P(*r.royston_p) : "");
    if (r.royston_h && r.royston_p) {
      const stats::RoystonConsistency rc = stats::CheckReportedRoyston(*r.royston_h, *r.royston_p, 2);
      if (!rc.consistent) {
        p += flag(c.condition.name + ", reference: Royston H = " + Format("%g", *r.royston_h) + " and p = " +
                  P(*r.royston_p) + " cannot both hold: a chi-square with 1 to 2 degrees of freedom gives p = " +
                  Format("%.3f", rc.p_low) + ".." + Format("%.3f", rc.p_high) + " for this H.");
      }
    }
    std::string normal = opt(r.normal, r.normal && *r.normal ? "yes" : "no");
    if (r.normal && r.royston_p && *r.normal != (*r.royston_p >= 0.05)) {
      normal += flag(c.condition.name + ", reference: 'normal' disagrees with p >= 0.05.");
    }
    md << "| | reference | | | " << distance << " | "
       << opt(r.avg_angular_deviation_deg,
              r.avg_angular_deviation_deg ? Format("%g deg", *r.avg_angular_deviation_deg) : "")
       << " | "
       << opt(r.avg_ball_location_cm,
              r.avg_ball_location_cm ? Location(r.avg_ball_location_cm->x(), r.avg_ball_location_cm->y()) : "")
       << " | " << opt(r.royston_h, r.royston_h ? Format("%g", *r.royston_h) : "") << " | " << p << " | " << normal
       << " |\n";
  }
  if (!flags.empty()) {
    md << "\nInconsistent reference values (found by the checks of stats/reported_statistics.h):\n\n";
    for (size_t i = 0; i < flags.size(); ++i) md << "(" << i + 1 << ") " << flags[i] << "\n";
  }
  std::string variants;
  for (const SuiteCondition& c : suite.conditions) {
    const nlohmann::json v = VariantJson(c.condition);
    std::string what;
    for (const auto& [name, value] : v["engine"].items()) what += (what.empty() ? "" : ", ") + name + " = " + value.dump();
    if (v.contains("keyframe_file")) what += (what.empty() ? "" : ", ") + std::string("key-frame file ") + v["keyframe_file"].get<std::string>();
    if (v.contains("demonstration_file")) what += (what.empty() ? "" : ", ") + std::string("demonstration ") + v["demonstration_file"].get<std::string>();
    if (v.contains("motor_model_file")) what += (what.empty() ? "" : ", ") + std::string("motor model ") + v["motor_model_file"].get<std::string>();
    if (v.contains("effects")) what += (what.empty() ? "" : ", ") + std::string("effects ") + v["effects"]["file"].get<std::string>();
    if (v.contains("robot")) what += (what.empty() ? "" : ", ") + std::string("robot ") + v["robot"].get<std::string>();
    if (v["world"] != WorldContext(harness::WorldConfig{})) what += (what.empty() ? "" : ", ") + std::string("world ") + v["world"].dump();
    if (!what.empty()) variants += "- `" + c.condition.name + "`: " + what + "\n";
  }
  if (!variants.empty()) md << "\nVariants (what a condition changes from the built-in kick):\n\n" << variants;
  if (!comparisons.empty()) {
    md << "\nComparisons (one-sided Welch t-tests):\n\n";
    md << "| hypothesis | means | t | df | p | significant |\n|---|---|---:|---:|---:|---|\n";
    for (const nlohmann::json& c : comparisons) {
      const bool distance = c["metric"] == "distance_m";
      const char* unit = distance ? "%.3f m" : "%.2f deg";
      md << "| mean " << (distance ? "distance" : "angular deviation") << ": " << c["less"].get<std::string>()
         << " < " << c["greater"].get<std::string>() << " | " << Format(unit, c["mean_less"].get<double>())
         << " vs " << Format(unit, c["mean_greater"].get<double>()) << " | " << Format("%.2f", c["t"].get<double>())
         << " | " << Format("%.1f", c["df"].get<double>()) << " | " << P(c["p_value"].get<double>()) << " | "
         << (c["significant"].get<bool>() ? "yes" : "no") << " (alpha " << Format("%g", c["alpha"].get<double>())
         << ") |\n";
    }
  }
  md << "\nBall rest positions per condition (the paper's Fig. 7; red +: the ball's start):\n\n";
  for (const SuiteCondition& c : suite.conditions) {
    md << "![" << c.condition.name << "](" << c.condition.name << "/rest_positions.png)\n";
  }
  for (const SuiteCondition& c : suite.conditions) {
    if (!c.trace) continue;
    md << "\nTrace of " << c.condition.name << ", trial 0 ([3-D view](" << c.condition.name
       << "/view.html)): the ZMP against its reference, and the robot in one panel per phase:\n\n";
    for (const char* png : {"zmp_x", "zmp_y", "robot_side", "robot_front"}) {
      md << "![" << png << "](" << c.condition.name << "/" << png << ".png)\n";
    }
  }
  return md.str();
}

}  // namespace kickbench::engine
