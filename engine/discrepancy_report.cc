// The discrepancy workflow's outputs: the overlay (TOML), the JSON, the Markdown report with
// its figures, and the terminal's four steps.
#include <cmath>
#include <filesystem>
#include <sstream>

#include "engine/discrepancy.h"
#include "engine/effects_file.h"
#include "engine/files.h"
#include "plotting/figure.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;
constexpr double kDegPerRad = 180.0 / M_PI;

std::string Num(double v) { return std::isfinite(v) ? Format("%.4g", v) : "-"; }

std::string TestsTable(const std::vector<ObservableTest>& tests) {
  std::ostringstream o;
  o << "| dataset | observable | test | gap | +- | mde | statistic | p | p (Holm) | |\n"
       "|---|---|---|---:|---:|---:|---:|---:|---:|---|\n";
  for (const ObservableTest& t : tests) {
    o << "| " << t.dataset << " | " << t.observable << " | " << t.test << " | " << Num(t.gap) << " " << t.unit << " | "
      << Num(t.gap_sd) << " | " << (t.mde > 0 ? Num(t.mde) : "") << " | " << Num(t.statistic) << " | "
      << Format("%.3g", t.p) << " | " << Format("%.3g", t.p_holm) << " | " << (t.rejected ? "**disagrees**" : "") << " |\n";
  }
  return o.str();
}

std::string Interval(const std::array<double, 2>& ci) { return "[" + Num(ci[0]) + ", " + Num(ci[1]) + "]"; }

std::string JointsKey(const harness::EffectSetting& s) {
  std::string out;
  for (const std::string& j : s.joints) out += (out.empty() ? "\"" : ", \"") + j + "\"";
  return out;
}

std::vector<double> Col(const Eigen::MatrixXd& m, Eigen::Index c, double scale = 1.0) {
  std::vector<double> v(m.rows());
  for (Eigen::Index i = 0; i < m.rows(); ++i) v[i] = m(i, c) * scale;
  return v;
}

// The held-out dataset's figure: residuals (joints), tracks (ball) or rest clouds (kicks),
// before and after the overlay. Returns the PNG's file name ("" if none was rendered).
std::string ShrinkFigure(const std::string& dir, const MeasuredDataset& d, const ShrinkResult& s) {
  plotting::Figure f;
  const std::string stem = "show_" + d.name;
  if (d.kind == DataKind::kJoints) {
    Eigen::Index worst = 0;
    (s.before.residual.colwise().squaredNorm()).maxCoeff(&worst);
    std::vector<double> t(d.log.t.data(), d.log.t.data() + d.log.t.size());
    f.title = d.name + ": " + d.log.joints[worst] + " residual (measured - simulated) before and after the overlay";
    f.x_label = "t (s)";
    f.y_label = "residual (deg)";
    f.x_column = "t_s";
    f.y_column = "residual_deg";
    f.AddLine("before", t, Col(s.before.residual, worst, kDegPerRad)).color = "#d62728";
    f.AddLine("after", t, Col(s.after.residual, worst, kDegPerRad)).color = "#1f77b4";
    f.width_px = 1200;
  } else if (d.kind == DataKind::kBall) {
    f.title = d.name + ": ball track, measured and simulated before and after";
    f.x_label = "x (m)";
    f.y_label = "y (m)";
    f.x_column = "x_m";
    f.y_column = "y_m";
    f.equal_aspect = true;
    f.AddScatter("measured", Col(d.track.p, 0), Col(d.track.p, 1)).color = "black";
    f.AddLine("simulated before", Col(s.before.sim, 0), Col(s.before.sim, 1)).color = "#d62728";
    f.AddLine("simulated after", Col(s.after.sim, 0), Col(s.after.sim, 1)).color = "#1f77b4";
  } else {
    f.title = d.name + ": rest locations, measured and simulated before and after";
    f.x_label = d.kind == DataKind::kKicks ? "rest y (m)" : "lateral (m)";
    f.y_label = d.kind == DataKind::kKicks ? "rest x (m)" : "forward (m)";
    f.x_column = "y_m";
    f.y_column = "x_m";
    f.equal_aspect = true;
    std::vector<double> mx, my, bx, by, ax, ay;
    for (const MeasuredKick& k : d.kicks) mx.push_back(k.p_Rest.y()), my.push_back(k.p_Rest.x());
    for (const auto& c : s.before.sim_rest) {
      for (const Eigen::Vector2d& p : c) bx.push_back(p.y()), by.push_back(p.x());
    }
    for (const auto& c : s.after.sim_rest) {
      for (const Eigen::Vector2d& p : c) ax.push_back(p.y()), ay.push_back(p.x());
    }
    if (!mx.empty()) f.AddScatter("measured", mx, my).color = "black";
    f.AddScatter("simulated before", bx, by).color = "#d62728";
    f.AddScatter("simulated after", ax, ay).color = "#1f77b4";
  }
  const plotting::FigureFiles files = plotting::WriteFigure(f, fs::path(dir) / stem);
  return files.png_written ? stem + ".png" : "";
}

}  // namespace

std::string DiscrepancyOverlayToml(const DiscrepancyResult& r) {
  std::ostringstream o;
  o << "# Written by `kickbench discrepancy` (docs/discrepancy.md): " << r.summary << "\n";
  if (r.overlay.empty()) {
    o << "# Nothing to add.\n";
    return o.str();
  }
  for (const harness::EffectSetting& s : r.overlay) {
    const harness::EffectInfo* info = harness::FindEffect(s.name);
    const CandidateFit* fit = nullptr;
    for (const CandidateFit& f : r.candidates) {
      if (f.effect == s.name && !f.screened_out) fit = &f;
    }
    o << "\n[effects." << s.name << "]\n";
    for (size_t i = 0; i < info->params.size(); ++i) {
      if (s.values[i] == info->params[i].off && !(fit != nullptr && fit->params.size() == 1 && fit->params[0] == info->params[i].name)) continue;
      o << info->params[i].name << " = " << Format("%.6g", s.values[i]);
      if (fit != nullptr) {
        for (size_t k = 0; k < fit->params.size(); ++k) {
          if (fit->params[k] == info->params[i].name) o << "   # 95 % interval " << Interval(fit->ci[k]);
        }
      }
      o << "\n";
    }
    if (fit != nullptr && s.name == "field_slope") {
      o << "# 95 % intervals of the downhill vector (deg): x " << Interval(fit->ci[0]) << ", y " << Interval(fit->ci[1]) << "\n";
    }
    if (info->target == harness::EffectTarget::kJoints && !s.joints.empty()) o << "joints = [" << JointsKey(s) << "]\n";
  }
  return o.str();
}

nlohmann::json DiscrepancyJson(const DiscrepancyPlan& plan, const DiscrepancyResult& r) {
  const auto tests = [](const std::vector<ObservableTest>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const ObservableTest& t : v) {
      a.push_back({{"dataset", t.dataset}, {"observable", t.observable}, {"test", t.test}, {"unit", t.unit},
                   {"gap", t.gap}, {"gap_sd", t.gap_sd}, {"mde", t.mde}, {"statistic", t.statistic}, {"p", t.p},
                   {"p_holm", t.p_holm}, {"disagrees", t.rejected}});
    }
    return a;
  };
  nlohmann::json datasets = nlohmann::json::array();
  for (const MeasuredDataset& d : plan.datasets) {
    datasets.push_back({{"name", d.name}, {"kind", DataKindName(d.kind)}, {"file", d.file},
                        {"role", d.holdout ? "holdout" : "fit"}, {"conditions", d.conditions}});
  }
  nlohmann::json candidates = nlohmann::json::array();
  for (const CandidateFit& f : r.candidates) {
    nlohmann::json c = {{"effect", f.effect}, {"aic", f.aic}, {"objective", f.objective}, {"improvement", f.improvement},
                        {"screened_out", f.screened_out}, {"explains", f.explains}, {"evaluations", f.evaluations}};
    for (size_t k = 0; k < f.params.size(); ++k) {
      c["params"][f.params[k]] = {{"value", f.values[k]}, {"ci95", {f.ci[k][0], f.ci[k][1]}}};
    }
    if (!f.screened_out) c["setting"] = EffectsJson({f.setting})[0];
    candidates.push_back(c);
  }
  nlohmann::json shrink = nlohmann::json::array();
  for (const ShrinkResult& s : r.shrink) {
    shrink.push_back({{"dataset", s.dataset}, {"unit", s.unit}, {"gap_before", s.gap_before}, {"gap_after", s.gap_after},
                      {"excess_before", s.excess_before}, {"excess_after", s.excess_after},
                      {"shrink", std::isfinite(s.shrink) ? nlohmann::json(s.shrink) : nlohmann::json(nullptr)},
                      {"shrink_ci95", std::isfinite(s.shrink_ci[0]) ? nlohmann::json({s.shrink_ci[0], s.shrink_ci[1]}) : nlohmann::json(nullptr)}});
  }
  return {{"plan", plan.path},
          {"model_effects", plan.model_effects_file},
          {"settings", {{"alpha", plan.settings.alpha}, {"seed", plan.settings.seed}, {"null_samples", plan.settings.null_samples}, {"ball_null_samples", plan.settings.ball_null_samples},
                        {"fit_kicks", plan.settings.fit_kicks}, {"check_kicks", plan.settings.check_kicks},
                        {"refine", plan.settings.refine}, {"ambiguity_aic", plan.settings.ambiguity_aic}}},
          {"datasets", datasets},
          {"verdict", VerdictName(r.verdict)},
          {"named", r.named},
          {"rival", r.rival},
          {"separating_measurement", r.separating_measurement},
          {"summary", r.summary},
          {"find", tests(r.find)},
          {"find_holdout", tests(r.find_holdout)},
          {"after_fit", tests(r.after_fit)},
          {"candidates", candidates},
          {"overlay", EffectsJson(r.overlay)},
          {"shrink", shrink},
          {"cost", {{"simulated_kicks", r.simulated_kicks}, {"simulated_logs", r.simulated_logs},
                    {"simulated_tracks", r.simulated_tracks}, {"seconds", r.seconds}}}};
}

std::string DiscrepancyText(const DiscrepancyResult& r) {
  std::ostringstream o;
  int rejected = 0;
  for (const ObservableTest& t : r.find) rejected += t.rejected;
  o << "1. find: " << rejected << " of " << r.find.size() << " tests of the fitting data reject agreement\n";
  for (const ObservableTest& t : r.find) {
    if (t.rejected) o << "     " << t.dataset << " " << t.observable << ": gap " << Num(t.gap) << " " << t.unit << " (" << t.test << ", p " << Format("%.2g", t.p_holm) << " Holm)\n";
  }
  if (r.verdict == Verdict::kNoMissingEffect) {
    o << "2. name: " << r.summary << "\n";
    return o.str();
  }
  o << "2. name: " << r.summary << "\n";
  for (size_t i = 0; i < r.candidates.size() && i < 5; ++i) {
    const CandidateFit& f = r.candidates[i];
    o << "     " << (i + 1) << ". " << f.effect << "  AIC " << Format("%.1f", f.aic) << (f.screened_out ? " (screen)" : "");
    for (size_t k = 0; k < f.params.size(); ++k) o << "  " << f.params[k] << " " << Num(f.values[k]) << " " << Interval(f.ci[k]);
    o << "\n";
  }
  if (r.overlay.empty()) {
    o << "3. add: nothing (no effect explains the disagreement)\n";
  } else {
    o << "3. add: overlay.toml with " << r.overlay[0].name << "\n";
  }
  if (r.shrink.empty()) {
    o << "4. show: no held-out data" << (r.overlay.empty() ? " shown (nothing added)" : "") << "\n";
  }
  for (const ShrinkResult& s : r.shrink) {
    o << "4. show: " << s.dataset << ": gap " << Num(s.gap_before) << " -> " << Num(s.gap_after) << " " << s.unit
      << ", excess over noise " << Num(s.excess_before) << " -> " << Num(s.excess_after) << ", shrink "
      << (std::isfinite(s.shrink) ? Format("%.0f %%", 100 * s.shrink) : "-") << " (95 % "
      << (std::isfinite(s.shrink_ci[0]) ? Format("%.0f", 100 * s.shrink_ci[0]) + " to " + Format("%.0f %%", 100 * s.shrink_ci[1]) : "-")
      << ")\n";
  }
  o << "cost: " << r.simulated_kicks << " simulated kicks, " << r.simulated_logs << " joint-log and " << r.simulated_tracks
    << " ball-track replays, " << Format("%.0f", r.seconds) << " s\n";
  return o.str();
}

void WriteDiscrepancy(const std::string& dir, const DiscrepancyPlan& plan, const DiscrepancyResult& r,
                      const nlohmann::json& context) {
  fs::create_directories(dir);
  nlohmann::json doc = DiscrepancyJson(plan, r);
  doc["context"] = context;
  WriteFileAtomically(dir + "/overlay.toml", DiscrepancyOverlayToml(r));
  std::ostringstream md;
  md << "# Discrepancy: " << plan.path << "\n\n**Verdict: " << VerdictName(r.verdict) << ".** " << r.summary << "\n\n";
  md << "Datasets:\n\n| name | kind | role | file |\n|---|---|---|---|\n";
  for (const MeasuredDataset& d : plan.datasets) {
    md << "| " << d.name << " | " << DataKindName(d.kind) << " | " << (d.holdout ? "held out" : "fit") << " | " << d.file << " |\n";
  }
  md << "\n## 1. Find\n\nThe fitting data replayed with the current model"
     << (plan.model_effects_file.empty() ? "" : " (overlay " + plan.model_effects_file + ")")
     << ". gap: the disagreement (joints, ball: the residual's rms beyond the noise's; kicks: the mean rest "
        "locations' distance), mde: the smallest gap the test would detect. Holm's step-down over every test, "
        "family-wise alpha " << Format("%g", plan.settings.alpha) << ".\n\n" << TestsTable(r.find);
  if (!r.find_holdout.empty()) md << "\nHeld-out data, current model (not used by the fits):\n\n" << TestsTable(r.find_holdout);
  if (r.verdict != Verdict::kNoMissingEffect) {
    md << "\n## 2. Name\n\nEach candidate fitted to the fitting data (objective: the whitened residuals' sum of "
          "squares; AIC = objective + 2 k). \"screen\": ranked by the linear screen only.\n\n"
          "| rank | effect | parameters (95 % interval) | objective | improvement | AIC | explains | evaluations |\n"
          "|---:|---|---|---:|---:|---:|---|---:|\n";
    for (size_t i = 0; i < r.candidates.size(); ++i) {
      const CandidateFit& f = r.candidates[i];
      std::string params;
      for (size_t k = 0; k < f.params.size(); ++k) params += f.params[k] + " " + Num(f.values[k]) + " " + Interval(f.ci[k]) + "; ";
      md << "| " << i + 1 << " | " << f.effect << " | " << (f.screened_out ? "(screen)" : params) << " | " << Num(f.objective)
         << " | " << Num(f.improvement) << " | " << Num(f.aic) << " | " << (f.screened_out ? "" : f.explains ? "yes" : "no") << " | "
         << f.evaluations << " |\n";
    }
    md << "\n" << r.summary << "\n";
    if (!r.after_fit.empty()) md << "\nThe fitting data with the best candidate:\n\n" << TestsTable(r.after_fit);
    md << "\n## 3. Add\n\n";
    if (r.overlay.empty()) {
      md << "Nothing: no effect explains the disagreement.\n";
    } else {
      md << "`overlay.toml`, ready for `kick`, `run` and `gate` (`--effects`, or the suite key `effects`):\n\n```toml\n"
         << DiscrepancyOverlayToml(r) << "```\n";
    }
    md << "\n## 4. Show\n\n";
    if (r.shrink.empty()) md << "No held-out data" << (r.overlay.empty() ? " shown: nothing was added" : "") << ".\n";
    if (!r.shrink.empty()) {
      md << "The held-out data with the current model and with the overlay (a seed neither Find nor the fits used). "
            "excess: the whitened statistic beyond its null expectation; shrink = 1 - after / before, with a "
            "bootstrap 95 % interval.\n\n| dataset | gap before | gap after | excess before | excess after | shrink | 95 % |\n"
            "|---|---:|---:|---:|---:|---:|---|\n";
      for (const ShrinkResult& s : r.shrink) {
        md << "| " << s.dataset << " | " << Num(s.gap_before) << " " << s.unit << " | " << Num(s.gap_after) << " | "
           << Num(s.excess_before) << " | " << Num(s.excess_after) << " | "
           << (std::isfinite(s.shrink) ? Format("%.0f %%", 100 * s.shrink) : "-") << " | " << Interval(s.shrink_ci) << " |\n";
      }
      for (const ShrinkResult& s : r.shrink) {
        for (const MeasuredDataset& d : plan.datasets) {
          if (d.name != s.dataset) continue;
          const std::string png = ShrinkFigure(dir, d, s);
          if (!png.empty()) md << "\n![" << d.name << "](" << png << ")\n";
        }
      }
    }
  }
  md << "\nCost: " << r.simulated_kicks << " simulated kicks, " << r.simulated_logs << " joint-log and "
     << r.simulated_tracks << " ball-track replays, " << Format("%.0f", r.seconds) << " s.\n";
  WriteFileAtomically(dir + "/report.md", md.str());
  WriteFileAtomically(dir + "/discrepancy.json", doc.dump(2) + "\n");
}

}  // namespace kickbench::engine
