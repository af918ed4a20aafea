// The discrepancy workflow (`kickbench discrepancy`, docs/discrepancy.md): where do simulation
// and a team's measurements disagree, which effect of the library (harness/effects.h) explains
// it, the overlay that adds it, and the gap on held-out data before and after.
//
//   1. Find.  Each measured dataset is replayed with the current model (engine/replay.h). Per
//      observable a gap, its uncertainty and a test of "simulation and measurement agree":
//        joint log   per joint: the residual's sum of squares and its Ljung-Box Q(20), each
//                    against its null distribution under the model: a parametric bootstrap
//                    (the log's commands simulated with the model's encoder noise, seeds of
//                    their own), matched by a scaled chi^2 (stats/time_series.h);
//        ball track  the residual's sum of squares standardised by the vision noise model, and
//                    its Ljung-Box Q(10), against the same kind of bootstrap null;
//        kicks       per condition: Hotelling's two-sample T^2 of the rest locations, and an F
//                    test of the distances' variances (dispersion);
//        aggregates  per condition of a paper's table: its mean rest location against the
//                    simulated mean, chi^2(2) with the simulated covariance and n = 30.
//      Holm's step-down controls the family-wise error over every test of the fitting data.
//      None rejected: "no missing effect found", with each observable's minimum detectable gap.
//   2. Name.  Each effect that can show in a disagreeing dataset is fitted to the fitting data,
//      the simulation in the loop with common random numbers (fixed seeds): a grid over the
//      search range then Brent's method (Boost.Math), BOBYQA (NLopt) for two parameters. The
//      objective is the sum of the datasets' standardised statistics (chi^2-like units), the
//      score its AIC (objective + 2 k). Verdicts:
//        named X                      X is best by more than `ambiguity_aic` and, with it, no
//                                     test of the fitting data rejects;
//        ambiguous between X and Y    within `ambiguity_aic`, with the measurement that
//                                     separates them;
//        unexplained structure remains  even the best leaves a rejected test (or none improves
//                                     the fit significantly).
//      With kick data (expensive), a linear screen first: each candidate probed once, the
//      best `refine` of them fitted.
//   3. Add.   The named (or best) effect with its fitted parameters and 95 % profile-likelihood
//      intervals, as an overlay (engine/effects_file.h) for kick, run and gate.
//   4. Show.  On the held-out datasets: the gap before and after the overlay (the statistics'
//      excess over their null expectation), the shrink with a bootstrap interval, figures.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/executor.h"
#include "engine/trial_source.h"
#include "engine/measured_data.h"
#include "engine/suite.h"
#include "harness/effects.h"
#include "robot_model/robot_model.h"

namespace kickbench::engine {

enum class DataKind { kJoints, kBall, kKicks, kAggregates };
const char* DataKindName(DataKind kind);  // "joints", "ball", "kicks", "aggregates"

// One measured dataset of a plan.
struct MeasuredDataset {
  std::string name;
  DataKind kind = DataKind::kJoints;
  bool holdout = false;
  std::string file;                    // resolved path; aggregates: the suite's
  JointLog log;                        // joints
  BallTrack track;                     // ball
  std::vector<MeasuredKick> kicks;     // kicks: those of `conditions`
  Suite suite;                         // kicks, aggregates
  std::vector<std::string> conditions; // kicks, aggregates: the suite's conditions used
};

struct DiscrepancySettings {
  double alpha = 0.05;          // family-wise, over every test of the fitting (or held-out) data
  uint64_t seed = 1001;         // the simulation's: its kicks and its null samples
  int null_samples = 40;        // bootstrap replays per joint log (a scaled chi^2 matched to them)
  // Bootstrap replays per ball track: its tests' p-values are ranks among them (a track's
  // refitted launch gives its statistics a heavier tail than a scaled chi^2), so the smallest
  // is 1 / (n + 1), which must lie below the Holm family's first level alpha / tests.
  int ball_null_samples = 399;
  int fit_kicks = 8;            // simulated kicks per condition inside fits (common random numbers)
  int check_kicks = 30;         // per condition for Find and Show
  int refine = 3;               // kick data: candidates fitted after the linear screen
  double ambiguity_aic = 6.0;   // AIC difference below which two candidates are ambiguous
  double ball_noise_sd_m = 0.01, ball_noise_per_m = 0.02;  // the vision model of ball tracks
  int ball_fit_samples = 10;    // first samples of a track its launch is fitted to (replay ball)
  std::vector<std::string> candidates;  // effects to consider; empty: the whole library
};

struct DiscrepancyPlan {
  std::string path;
  std::vector<MeasuredDataset> datasets;
  harness::EffectList model_effects;  // the current model's overlay
  std::string model_effects_file;     // "" if none
  DiscrepancySettings settings;
};
// MEASURED.toml (docs/discrepancy.md); files relative to its directory. One-line errors
// (std::invalid_argument) naming the file and key.
DiscrepancyPlan LoadDiscrepancyPlan(const std::string& path, const robot_model::RobotModel& model);
DiscrepancyPlan ParseDiscrepancyPlan(const std::string& text, const std::string& source, const std::string& base_dir,
                                     const robot_model::RobotModel& model);

// One test of "simulation and measurement agree".
struct ObservableTest {
  std::string dataset, observable, test;
  std::string unit;              // of gap and mde
  double gap = 0.0, gap_sd = 0.0;  // the disagreement in physical units and its standard error
  double statistic = 0.0, p = 1.0, p_holm = 1.0;
  double mde = 0.0;              // the smallest gap this test would detect (at its Holm level)
  bool rejected = false;
};

// What one model predicts for every dataset, set against the measurement.
struct DatasetComparison {
  // joints / ball: simulated channels (samples x channels) and residuals (measured - simulated)
  Eigen::MatrixXd sim, residual;
  // kicks / aggregates: per condition, the simulated rest points
  std::vector<std::vector<Eigen::Vector2d>> sim_rest;
  double objective = 0.0;  // this dataset's standardised statistic
};

struct CandidateFit {
  std::string effect;
  std::vector<std::string> params;       // the fitted ones
  std::vector<double> values;            // fitted values, params order
  std::vector<std::array<double, 2>> ci; // 95 % intervals
  harness::EffectSetting setting;        // as the overlay writes it
  double objective = 0.0, aic = 0.0, improvement = 0.0;  // improvement: base objective - objective
  bool screened_out = false;             // kick screen: not refined
  bool explains = false;                 // with it, no test of the fitting data rejects
  int evaluations = 0;
};

struct ShrinkResult {
  std::string dataset;
  std::string unit;
  double gap_before = 0.0, gap_after = 0.0;        // physical units
  double excess_before = 0.0, excess_after = 0.0;  // standardised excess over the null
  double shrink = 0.0;                              // 1 - excess_after / excess_before
  std::array<double, 2> shrink_ci = {0.0, 0.0};     // bootstrap 95 %
  DatasetComparison before, after;
};

enum class Verdict { kNoMissingEffect, kNamed, kAmbiguous, kUnexplained };
const char* VerdictName(Verdict v);  // "no missing effect", "named", "ambiguous", "unexplained"

struct DiscrepancyResult {
  std::vector<ObservableTest> find;           // fitting data, with the current model
  std::vector<ObservableTest> find_holdout;   // held-out data, with the current model
  std::vector<ObservableTest> after_fit;      // fitting data, with the best effect
  std::vector<CandidateFit> candidates;       // ranked, best first
  Verdict verdict = Verdict::kNoMissingEffect;
  std::string named;                          // the named (or best) effect
  std::string rival;                          // ambiguous: the other
  std::string separating_measurement;         // ambiguous: what would separate them
  std::string summary;                        // one paragraph for the terminal and the report
  harness::EffectList overlay;                // what Add writes (empty if nothing named)
  std::vector<ShrinkResult> shrink;           // held-out data
  std::vector<DatasetComparison> fit_before;  // fitting data, current model (figures)
  int simulated_kicks = 0, simulated_logs = 0, simulated_tracks = 0;  // the cost
  double seconds = 0.0;
};

// Progress lines ("find: ...") for long runs; may be empty.
using DiscrepancyProgress = std::function<void(const std::string&)>;

DiscrepancyResult RunDiscrepancy(const robot_model::RobotModel& model, const DiscrepancyPlan& plan,
                                 const Executor& executor, const DiscrepancyProgress& progress = {});

// The workflow's simulated kicks for a remote MPI rank (engine/trial_source.h): each kick
// condition it simulates is named by its dataset, condition, extra effects and seed, and
// rebuilt from `plan` by that name. The joint-log and ball-track replays run on rank 0.
std::unique_ptr<TrialSource> DiscrepancyTrialSource(const DiscrepancyPlan& plan, const robot_model::RobotModel& model,
                                                    const std::string& robot_sidecar);

// The overlay as TOML (with the intervals and the evidence as comments).
std::string DiscrepancyOverlayToml(const DiscrepancyResult& r);
nlohmann::json DiscrepancyJson(const DiscrepancyPlan& plan, const DiscrepancyResult& r);
// DIR/report.md (with figures DIR/*.png), DIR/discrepancy.json, DIR/overlay.toml.
void WriteDiscrepancy(const std::string& dir, const DiscrepancyPlan& plan, const DiscrepancyResult& r,
                      const nlohmann::json& context);
// The four steps for the terminal.
std::string DiscrepancyText(const DiscrepancyResult& r);

}  // namespace kickbench::engine
