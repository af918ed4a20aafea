// The discrepancy workflow's four steps (engine/discrepancy.h). Every dataset's comparison with
// a model is reduced to a whitened residual vector e (objective = |e|^2, chi^2-like units):
//   joints/ball  e = residual / sqrt(a_c), a_c the scale of channel c's scaled-chi^2 null;
//   kicks        e_c = L_c^-1 (measured mean - simulated mean), L_c L_c^T = S_c (1/n_m + 1/n_s);
//   aggregates   the same with the simulated covariance and n_m = 30.
// The fits minimise |e|^2; the linear screen and the two-parameter intervals use e itself.
#include "engine/discrepancy.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/tools/minima.hpp>
#include <nlopt.hpp>
#include <tbb/parallel_for.h>

#include "engine/condition.h"
#include "engine/effects_file.h"
#include "engine/runner.h"
#include "engine/files.h"
#include "engine/replay.h"
#include "harness/random.h"
#include "harness/world.h"
#include "stats/location_tests.h"
#include "stats/time_series.h"
#include "text/echo.h"

namespace kickbench::engine {
namespace {

constexpr int kJointLags = 20, kBallLags = 10;
constexpr double kAggregateKicks = 30.0;  // the paper's kicks per condition
constexpr double kDegPerRad = 180.0 / M_PI;

// ---------------------------------------------------------------------------------------------
// The effects: which datasets can show them, where their parameters are searched.

bool Shows(const harness::EffectInfo& e, const MeasuredDataset& d) {
  static const std::set<std::string> kTrackEffects = {"rolling_deceleration", "rolling_drag", "air_drag", "field_slope",
                                                     "ball_floor_friction"};
  switch (d.kind) {
    case DataKind::kJoints:
      return e.target == harness::EffectTarget::kJoints ||
             (d.log.rig == Rig::kStanding && e.target == harness::EffectTarget::kRobot);
    case DataKind::kBall: return kTrackEffects.count(e.name) > 0;
    case DataKind::kKicks:
    case DataKind::kAggregates: return true;
  }
  return false;
}

// The parameters a fit searches (torso_mass: its mass, at the torso frame's origin).
struct SearchParam {
  int index = 0;  // into EffectInfo::params
  double lo = 0.0, hi = 0.0;
  bool integer = false;
};

std::vector<SearchParam> SearchParams(const harness::EffectInfo& e) {
  std::vector<SearchParam> out;
  for (size_t i = 0; i < e.params.size(); ++i) {
    const harness::EffectParamInfo& p = e.params[i];
    if (e.name == "torso_mass" && i > 0) continue;
    SearchParam s;
    s.index = static_cast<int>(i);
    s.integer = p.integer;
    const double width = p.prior_high - p.prior_low;
    s.lo = p.prior_low == p.off ? p.off : std::max(p.min, p.prior_low - 0.25 * width);
    s.hi = std::min(p.max, p.prior_high + 0.25 * width);
    if (p.integer) s.lo = std::round(s.lo), s.hi = std::max(s.lo + 1, std::round(s.hi + 1));
    out.push_back(s);
  }
  if (e.name == "field_slope") {  // searched as the downhill vector (x, y) in degrees
    out = {{0, -1.25, 1.25, false}, {1, -1.25, 1.25, false}};
  }
  return out;
}

// The setting for search values x (field_slope: x is the downhill vector).
harness::EffectSetting Setting(const harness::EffectInfo& e, const std::vector<SearchParam>& sp, const std::vector<double>& x,
                               const std::vector<std::string>& joints) {
  harness::EffectSetting s;
  s.name = e.name;
  for (const harness::EffectParamInfo& p : e.params) s.values.push_back(p.off);
  if (e.name == "field_slope") {
    s.values[0] = std::hypot(x[0], x[1]);
    s.values[1] = std::atan2(x[1], x[0]) * kDegPerRad;
  } else {
    for (size_t i = 0; i < sp.size(); ++i) s.values[sp[i].index] = sp[i].integer ? std::round(x[i]) : x[i];
  }
  if (e.target == harness::EffectTarget::kJoints) s.joints = joints;
  return s;
}

// The model's overlay with `extra` in place of any setting of the same effect.
harness::EffectList Combine(const harness::EffectList& model, const harness::EffectList& extra) {
  harness::EffectList out;
  for (const harness::EffectSetting& s : model) {
    if (std::none_of(extra.begin(), extra.end(), [&](const harness::EffectSetting& e) { return e.name == s.name; })) {
      out.push_back(s);
    }
  }
  out.insert(out.end(), extra.begin(), extra.end());
  return out;
}

// A simulated kick condition of the workflow: dataset `di`'s condition `name` with the model's
// overlay and `extra`, trial seeds from `seed`. Its name says all of that (the dataset, the
// seed, each extra effect's values as the bits of the doubles), so that an MPI rank rebuilds
// it from the name alone (DiscrepancyTrialSource); its trial seeds stay those of `name`.
//   name@d<di>/s<seed, hex>[/<effect>=<value bits, hex>,...[:<joint>+...]]...
std::string Hex(uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%llx", static_cast<unsigned long long>(v));
  return buf;
}
std::string SimConditionName(size_t di, const std::string& name, const harness::EffectList& extra, uint64_t seed) {
  std::string out = name + "@d" + std::to_string(di) + "/s" + Hex(seed);
  for (const harness::EffectSetting& e : extra) {
    out += "/" + e.name + "=";
    for (size_t k = 0; k < e.values.size(); ++k) out += (k ? "," : "") + Hex(std::bit_cast<uint64_t>(e.values[k]));
    for (size_t k = 0; k < e.joints.size(); ++k) out += (k ? "+" : ":") + e.joints[k];
  }
  return out;
}

KickCondition SimCondition(const DiscrepancyPlan& plan, size_t di, const std::string& name,
                           const harness::EffectList& extra, uint64_t seed) {
  const MeasuredDataset& d = plan.datasets.at(di);
  const auto it = std::find_if(d.suite.conditions.begin(), d.suite.conditions.end(),
                               [&](const SuiteCondition& c) { return c.condition.name == name; });
  if (it == d.suite.conditions.end()) {
    throw std::invalid_argument("measured-data plan " + plan.path + ": dataset '" + d.name + "' has no condition '" +
                                name + "'");
  }
  KickCondition c = WithExtraEffects(it->condition, Combine(plan.model_effects, extra), "candidate overlay");
  if (c.mirror_of.empty() && c.seeds_of.empty()) c.seeds_of = c.name;
  c.name = SimConditionName(di, name, extra, seed);
  return c;
}

// SimConditionName read back: the dataset, the condition, the extra effects and the seed.
struct SimConditionKey {
  size_t dataset = 0;
  std::string condition;
  harness::EffectList extra;
  uint64_t seed = 0;
};
SimConditionKey ParseSimConditionName(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("discrepancy workflow: simulated condition '" + text + "': " + why);
  };
  const auto hex = [&](const std::string& v) {
    size_t used = 0;
    const unsigned long long x = v.empty() ? 0 : std::stoull(v, &used, 16);
    if (v.empty() || used != v.size()) throw bad("expected hex digits, got " + text::Quote(v));
    return static_cast<uint64_t>(x);
  };
  const auto split = [](const std::string& v, char sep) {
    std::vector<std::string> parts;
    size_t start = 0;
    for (size_t i = 0; i <= v.size(); ++i) {
      if (i == v.size() || v[i] == sep) parts.push_back(v.substr(start, i - start)), start = i + 1;
    }
    return parts;
  };
  SimConditionKey key;
  const size_t at = text.rfind('@');
  if (at == std::string::npos) throw bad("expected name@d<dataset>/s<seed>");
  key.condition = text.substr(0, at);
  const std::vector<std::string> parts = split(text.substr(at + 1), '/');
  if (parts.size() < 2 || parts[0].size() < 2 || parts[0][0] != 'd' || parts[1].size() < 2 || parts[1][0] != 's') {
    throw bad("expected name@d<dataset>/s<seed>");
  }
  key.dataset = static_cast<size_t>(std::stoul(parts[0].substr(1)));
  key.seed = hex(parts[1].substr(1));
  for (size_t i = 2; i < parts.size(); ++i) {
    const size_t eq = parts[i].find('=');
    if (eq == std::string::npos) throw bad("expected effect=values, got " + text::Quote(parts[i]));
    harness::EffectSetting e;
    e.name = parts[i].substr(0, eq);
    std::string values = parts[i].substr(eq + 1);
    const size_t colon = values.find(':');
    if (colon != std::string::npos) {
      e.joints = split(values.substr(colon + 1), '+');
      values.resize(colon);
    }
    for (const std::string& v : split(values, ',')) e.values.push_back(std::bit_cast<double>(hex(v)));
    key.extra.push_back(std::move(e));
  }
  return key;
}

// ---------------------------------------------------------------------------------------------
// Null distributions of the channel statistics (joints, ball).

struct Moments {
  double mean = 0.0, var = 0.0;
};
Moments MomentsOf(const std::vector<double>& v) {
  Moments m;
  for (double x : v) m.mean += x / static_cast<double>(v.size());
  for (double x : v) m.var += (x - m.mean) * (x - m.mean) / static_cast<double>(v.size() - 1);
  if (!(m.var > 0.0)) m.var = std::max(1e-30, 1e-6 * m.mean * m.mean);
  if (!(m.mean > 0.0)) m.mean = 1e-30;
  return m;
}

struct ChannelNull {
  stats::ScaledChiSquare ss_std, lb;  // standardised sum of squares, Ljung-Box Q
  Moments ss_raw;                     // physical sum of squares
  std::vector<double> ss_std_samples, lb_samples;  // ball tracks: the replays' statistics, sorted
};

// Bootstrap replays of a dataset's null: a joint log's or a ball track's.
int NullSamples(const DiscrepancySettings& s, DataKind kind) {
  return kind == DataKind::kJoints ? s.null_samples : s.ball_null_samples;
}

// The rank p-value of `x` among null samples (sorted): (1 + #{s >= x}) / (n + 1), valid at
// any n when the samples and the measurement are exchangeable under the null.
double RankUpperTail(const std::vector<double>& sorted, double x) {
  const auto at_least = sorted.end() - std::lower_bound(sorted.begin(), sorted.end(), x);
  return (1.0 + static_cast<double>(at_least)) / (1.0 + static_cast<double>(sorted.size()));
}

struct DatasetNull {
  std::vector<std::string> channels;
  std::vector<ChannelNull> channel;
  Eigen::MatrixXd sigma;  // per sample and channel: the standardisation (ball: vision sd; joints: 1)
};

// ---------------------------------------------------------------------------------------------

class Workflow {
 public:
  Workflow(const robot_model::RobotModel& model, const DiscrepancyPlan& plan, const Executor& executor,
           const DiscrepancyProgress& progress, DiscrepancyResult* result)
      : model_(model), plan_(plan), s_(plan.settings), executor_(executor), progress_(progress), r_(*result),
        setup_(model) {}

  void Run();

 private:
  void Say(const std::string& line) const {
    const std::lock_guard<std::mutex> lock(say_mutex_);
    if (progress_) progress_(line);
  }
  harness::WorldConfig World(const harness::EffectList& extra) const {
    harness::WorldConfig w;
    harness::ApplyEffects(Combine(plan_.model_effects, extra), "candidate overlay", model_, &w);
    return w;
  }

  // Simulation of one dataset under the model with `extra`; kicks with `kicks` per condition
  // from `seed`.
  DatasetComparison Compare(size_t d, const harness::EffectList& extra, int kicks, uint64_t seed);
  void Whiten(size_t d, DatasetComparison* c) const;
  Eigen::VectorXd Whitened(size_t d, const DatasetComparison& c) const;
  // The null of dataset d under the model with `extra`.
  DatasetNull BuildNull(size_t d, const harness::EffectList& extra);
  // The tests of `datasets` against `null` (joints, ball; default: the current model's).
  std::vector<ObservableTest> Tests(const std::vector<size_t>& datasets, const std::vector<DatasetComparison>& cmp,
                                    const std::map<size_t, DatasetNull>* null = nullptr) const;
  double NullObjective(size_t d) const;

  // The fitting data's whitened residuals under `extra` (fit_kicks, the fit seed).
  Eigen::VectorXd FitResidual(const harness::EffectList& extra, int* evaluations);
  // quick (kick data): a 3-point grid around `start` (the screen's prediction) instead of the range.
  CandidateFit Fit(const harness::EffectInfo& e, const std::vector<std::string>& joints, bool quick,
                   const std::vector<double>& start = {});
  void Screen(std::vector<CandidateFit>* fits, const std::vector<const harness::EffectInfo*>& effects,
              const std::vector<std::string>& joints);
  ShrinkResult Shrink(size_t d, const harness::EffectList& overlay);
  void Finish(std::chrono::steady_clock::time_point start);

  const robot_model::RobotModel& model_;
  const DiscrepancyPlan& plan_;
  const DiscrepancySettings& s_;
  const Executor& executor_;
  const DiscrepancyProgress& progress_;
  DiscrepancyResult& r_;
  KickSetup setup_;
  std::vector<size_t> fit_, holdout_;
  std::map<size_t, DatasetNull> null_;
  std::map<size_t, Eigen::Matrix2d> aggregate_cov_;  // simulated covariance per condition (flattened index)
  std::vector<DatasetComparison> base_fit_;          // the fitting data under the model (fit seed)
  std::vector<std::vector<Eigen::Matrix2d>> kick_cov_;  // per dataset and condition: measured covariance
  std::atomic<int> kicks_{0}, logs_{0}, tracks_{0};     // the cost
  mutable std::mutex say_mutex_;
};

DatasetComparison Workflow::Compare(size_t di, const harness::EffectList& extra, int kicks, uint64_t seed) {
  const MeasuredDataset& d = plan_.datasets[di];
  DatasetComparison c;
  switch (d.kind) {
    case DataKind::kJoints: {
      c.sim = SimulateJointLog(model_, d.log, World(extra));
      c.residual = d.log.meas - c.sim;
      logs_ += 1;
      break;
    }
    case DataKind::kBall: {
      const BallReplay b = ReplayBall(model_, d.track, World(extra), s_.ball_fit_samples);
      c.sim = b.sim;
      c.residual = d.track.p - b.sim;
      tracks_ += 1;
      break;
    }
    case DataKind::kKicks:
    case DataKind::kAggregates: {
      for (const std::string& name : d.conditions) {
        const KickCondition cond = SimCondition(plan_, di, name, extra, seed);
        const std::vector<harness::TrialOutcome> sim = RunCondition(model_, setup_, cond, kicks, seed, executor_);
        kicks_ += kicks;
        std::vector<Eigen::Vector2d> rest;
        for (const harness::TrialOutcome& o : sim) {
          // kicks: rest in the field frame; aggregates: displacement from the start.
          rest.push_back(d.kind == DataKind::kKicks ? o.p_WBallRest : Eigen::Vector2d(o.p_WBallRest - o.p_WBallStart));
        }
        c.sim_rest.push_back(std::move(rest));
      }
      break;
    }
  }
  return c;
}

Eigen::Vector2d MeanOf(const std::vector<Eigen::Vector2d>& v) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : v) m += p / static_cast<double>(v.size());
  return m;
}
Eigen::Matrix2d CovarianceOf(const std::vector<Eigen::Vector2d>& v) {
  const Eigen::Vector2d m = MeanOf(v);
  Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : v) c += (p - m) * (p - m).transpose() / static_cast<double>(v.size() - 1);
  return c + 1e-10 * Eigen::Matrix2d::Identity();
}

std::vector<Eigen::Vector2d> MeasuredRest(const MeasuredDataset& d, const std::string& condition) {
  std::vector<Eigen::Vector2d> out;
  for (const MeasuredKick& k : d.kicks) {
    if (k.condition == condition) out.push_back(k.p_Rest);
  }
  return out;
}

// The paper's mean location (lateral, forward) cm as a displacement (forward, lateral) m.
Eigen::Vector2d AggregateMean(const MeasuredDataset& d, const std::string& condition) {
  const auto it = std::find_if(d.suite.conditions.begin(), d.suite.conditions.end(),
                               [&](const SuiteCondition& c) { return c.condition.name == condition; });
  const Eigen::Vector2d cm = *it->reference->avg_ball_location_cm;
  return Eigen::Vector2d(cm.y(), cm.x()) / 100.0;
}

Eigen::VectorXd Workflow::Whitened(size_t di, const DatasetComparison& c) const {
  const MeasuredDataset& d = plan_.datasets[di];
  if (d.kind == DataKind::kJoints || d.kind == DataKind::kBall) {
    const DatasetNull& n = null_.at(di);
    Eigen::MatrixXd e = c.residual.cwiseQuotient(n.sigma);
    for (Eigen::Index j = 0; j < e.cols(); ++j) e.col(j) /= std::sqrt(n.channel[j].ss_std.scale);
    return Eigen::Map<const Eigen::VectorXd>(e.data(), e.size());
  }
  Eigen::VectorXd e(2 * d.conditions.size());
  for (size_t k = 0; k < d.conditions.size(); ++k) {
    const double ns = static_cast<double>(c.sim_rest[k].size());
    Eigen::Vector2d gap;
    Eigen::Matrix2d cov;
    if (d.kind == DataKind::kKicks) {
      const std::vector<Eigen::Vector2d> m = MeasuredRest(d, d.conditions[k]);
      gap = MeanOf(m) - MeanOf(c.sim_rest[k]);
      cov = kick_cov_[di][k] * (1.0 / static_cast<double>(m.size()) + 1.0 / ns);
    } else {
      gap = AggregateMean(d, d.conditions[k]) - MeanOf(c.sim_rest[k]);
      cov = aggregate_cov_.at(di * 1000 + k) * (1.0 / kAggregateKicks + 1.0 / ns);
    }
    e.segment<2>(2 * k) = cov.llt().matrixL().solve(gap);
  }
  return e;
}

void Workflow::Whiten(size_t di, DatasetComparison* c) const { c->objective = Whitened(di, *c).squaredNorm(); }

// The null: `null_samples` measured-like datasets from the model itself (encoder noise, or the
// vision model on the simulated track), each replayed as the measurement was.
DatasetNull Workflow::BuildNull(size_t di, const harness::EffectList& extra) {
  const MeasuredDataset& d = plan_.datasets[di];
  DatasetNull n;
  const harness::WorldConfig world = World(extra);
  Eigen::MatrixXd base_sim;
  if (d.kind == DataKind::kJoints) {
    n.channels = d.log.joints;
    n.sigma = Eigen::MatrixXd::Ones(d.log.meas.rows(), d.log.meas.cols());
    base_sim = SimulateJointLog(model_, d.log, world);
  } else {
    n.channels = {"ball_x", "ball_y"};
    const BallReplay b = ReplayBall(model_, d.track, world, s_.ball_fit_samples);
    base_sim = b.sim;
    // The vision noise where the ball was seen (the same for every model).
    n.sigma.resize(d.track.p.rows(), 2);
    for (Eigen::Index i = 0; i < d.track.p.rows(); ++i) {
      n.sigma.row(i).setConstant(s_.ball_noise_sd_m + s_.ball_noise_per_m * d.track.p.row(i).norm());
    }
  }
  const int channels = static_cast<int>(n.channels.size());
  const int samples = NullSamples(s_, d.kind);
  std::vector<Eigen::MatrixXd> residuals(samples);
  tbb::parallel_for(0, samples, [&](int b) {
    const uint64_t seed = harness::DeriveSeed(s_.seed, 0x6e756c6cULL + 7919ULL * di + static_cast<uint64_t>(b));
    if (d.kind == DataKind::kJoints) {
      residuals[b] = SimulateJointLog(model_, d.log, world, seed) - base_sim;
    } else {
      BallTrack t = d.track;
      std::mt19937_64 rng(seed);
      std::normal_distribution<double> normal;
      for (Eigen::Index i = 0; i < t.p.rows(); ++i) {
        for (int k = 0; k < 2; ++k) t.p(i, k) = base_sim(i, k) + n.sigma(i, k) * normal(rng);
      }
      residuals[b] = t.p - ReplayBall(model_, t, world, s_.ball_fit_samples).sim;
    }
  });
  (d.kind == DataKind::kJoints ? logs_ : tracks_) += samples + 1;
  const int lags = d.kind == DataKind::kJoints ? kJointLags : kBallLags;
  for (int c = 0; c < channels; ++c) {
    std::vector<double> ss_std, ss_raw, lb;
    for (const Eigen::MatrixXd& e : residuals) {
      ss_std.push_back(e.col(c).cwiseQuotient(n.sigma.col(c)).squaredNorm());
      ss_raw.push_back(e.col(c).squaredNorm());
      lb.push_back(stats::LjungBox(e.col(c), lags).q);
    }
    const Moments m_std = MomentsOf(ss_std), m_lb = MomentsOf(lb);
    ChannelNull cn{stats::ScaledChiSquare::FromMoments(m_std.mean, m_std.var),
                   stats::ScaledChiSquare::FromMoments(m_lb.mean, m_lb.var), MomentsOf(ss_raw), {}, {}};
    if (d.kind == DataKind::kBall) {
      std::sort(ss_std.begin(), ss_std.end());
      std::sort(lb.begin(), lb.end());
      cn.ss_std_samples = std::move(ss_std);
      cn.lb_samples = std::move(lb);
    }
    n.channel.push_back(std::move(cn));
  }
  return n;
}

double Workflow::NullObjective(size_t di) const {
  const MeasuredDataset& d = plan_.datasets[di];
  if (d.kind == DataKind::kJoints || d.kind == DataKind::kBall) {
    double sum = 0;
    for (const ChannelNull& c : null_.at(di).channel) sum += c.ss_std.dof;
    return sum;
  }
  return 2.0 * static_cast<double>(d.conditions.size());
}

std::vector<ObservableTest> Workflow::Tests(const std::vector<size_t>& datasets,
                                            const std::vector<DatasetComparison>& cmp,
                                            const std::map<size_t, DatasetNull>* null_in) const {
  const std::map<size_t, DatasetNull>& nulls = null_in != nullptr ? *null_in : null_;
  std::vector<ObservableTest> out;
  for (size_t i = 0; i < datasets.size(); ++i) {
    const size_t di = datasets[i];
    const MeasuredDataset& d = plan_.datasets[di];
    const DatasetComparison& c = cmp[i];
    if (d.kind == DataKind::kJoints || d.kind == DataKind::kBall) {
      const DatasetNull& n = nulls.at(di);
      const bool joints = d.kind == DataKind::kJoints;
      const double scale = joints ? kDegPerRad : 1.0;
      const double rows = static_cast<double>(c.residual.rows());
      for (size_t k = 0; k < n.channels.size(); ++k) {
        const ChannelNull& cn = n.channel[k];
        const Eigen::VectorXd e = c.residual.col(static_cast<Eigen::Index>(k));
        ObservableTest ss;
        ss.dataset = d.name;
        ss.observable = n.channels[k] + (joints ? " residual" : " residual");
        // joints: against the scaled chi^2 of the replays; ball: the rank among them.
        ss.test = joints ? "sum of squares vs bootstrap null" : "sum of squares, rank among bootstrap replays";
        ss.unit = joints ? "deg rms" : "m rms";
        ss.gap = std::sqrt(std::max(0.0, e.squaredNorm() - cn.ss_raw.mean) / rows) * scale;
        ss.gap_sd = std::sqrt(std::sqrt(cn.ss_raw.var) / rows) * scale;
        ss.statistic = e.cwiseQuotient(n.sigma.col(static_cast<Eigen::Index>(k))).squaredNorm();
        ss.p = joints ? cn.ss_std.UpperTail(ss.statistic) : RankUpperTail(cn.ss_std_samples, ss.statistic);
        out.push_back(ss);
        ObservableTest lb = ss;
        lb.test = "Ljung-Box Q(" + std::to_string(joints ? kJointLags : kBallLags) +
                  (joints ? ") vs bootstrap null" : "), rank among bootstrap replays");
        lb.statistic = stats::LjungBox(e, joints ? kJointLags : kBallLags).q;
        lb.p = joints ? cn.lb.UpperTail(lb.statistic) : RankUpperTail(cn.lb_samples, lb.statistic);
        lb.gap_sd = 0.0;
        lb.mde = 0.0;
        out.push_back(lb);
      }
    } else {
      for (size_t k = 0; k < d.conditions.size(); ++k) {
        const std::vector<Eigen::Vector2d>& sim = c.sim_rest[k];
        ObservableTest t;
        t.dataset = d.name;
        t.observable = d.conditions[k] + (d.kind == DataKind::kKicks ? " mean rest" : " mean location");
        t.unit = "m";
        const double ns = static_cast<double>(sim.size());
        if (d.kind == DataKind::kKicks) {
          const std::vector<Eigen::Vector2d> m = MeasuredRest(d, d.conditions[k]);
          Eigen::MatrixXd x(m.size(), 2), y(sim.size(), 2);
          for (size_t j = 0; j < m.size(); ++j) x.row(j) = m[j].transpose();
          for (size_t j = 0; j < sim.size(); ++j) y.row(j) = sim[j].transpose();
          const double nm = static_cast<double>(m.size());
          const Eigen::Vector2d gap = MeanOf(m) - MeanOf(sim);
          const Eigen::Matrix2d pooled = ((nm - 1) * CovarianceOf(m) + (ns - 1) * CovarianceOf(sim)) / (nm + ns - 2);
          const double f = 1.0 / nm + 1.0 / ns;
          t.test = "Hotelling two-sample T^2";
          t.gap = gap.norm();
          t.gap_sd = std::sqrt(gap.dot(pooled * gap) / std::max(1e-30, gap.squaredNorm()) * f);
          try {
            const stats::HotellingResult h = stats::HotellingT2(x, y, stats::Design::kIndependent);
            t.statistic = h.t2;
            t.p = h.p_value;
          } catch (const std::invalid_argument&) {
            t.statistic = 0.0, t.p = 1.0;
          }
          // Smallest mean shift detectable at the Holm family's first level, along the worst axis.
          const double m_tests = 2.0 * static_cast<double>(d.conditions.size());
          const double df2 = nm + ns - 3;
          const double fq = boost::math::quantile(boost::math::fisher_f(2, df2), 1 - s_.alpha / m_tests);
          const double t2crit = fq * 2.0 * (nm + ns - 2) / df2;
          t.mde = std::sqrt(t2crit * pooled.eigenvalues().real().maxCoeff() * f);
          out.push_back(t);
          // Dispersion: F test of the forward rest coordinates' variances (two-sided).
          Eigen::VectorXd dm(m.size()), ds(sim.size());
          for (size_t j = 0; j < m.size(); ++j) dm[j] = m[j].x();
          for (size_t j = 0; j < sim.size(); ++j) ds[j] = sim[j].x();
          const double vm = (dm.array() - dm.mean()).square().sum() / (nm - 1);
          const double vs = (ds.array() - ds.mean()).square().sum() / (ns - 1);
          ObservableTest v;
          v.dataset = d.name;
          v.observable = d.conditions[k] + " rest x sd";
          v.test = "F test of variances";
          v.unit = "m";
          v.gap = std::sqrt(vm) - std::sqrt(vs);
          v.gap_sd = std::sqrt(vm / (2 * (nm - 1)) + vs / (2 * (ns - 1)));
          v.statistic = vm / std::max(1e-30, vs);
          const boost::math::fisher_f fd(nm - 1, ns - 1);
          const double lower = boost::math::cdf(fd, v.statistic);
          v.p = std::min(1.0, 2.0 * std::min(lower, 1.0 - lower));
          v.mde = 0.0;
          out.push_back(v);
        } else {
          const Eigen::Vector2d gap = AggregateMean(d, d.conditions[k]) - MeanOf(sim);
          const Eigen::Matrix2d cov = CovarianceOf(sim) * (1.0 / kAggregateKicks + 1.0 / ns);
          t.test = "chi^2(2) of the mean location (simulated covariance, n = 30)";
          t.gap = gap.norm();
          t.gap_sd = std::sqrt(gap.dot(cov * gap) / std::max(1e-30, gap.squaredNorm()));
          t.statistic = gap.dot(cov.llt().solve(gap));
          t.p = stats::ChiSquareUpperTail(t.statistic, 2);
          const double m_tests = static_cast<double>(d.conditions.size());
          t.mde = std::sqrt(stats::ChiSquareQuantile(1 - s_.alpha / m_tests, 2) * cov.eigenvalues().real().maxCoeff());
          out.push_back(t);
        }
      }
    }
  }
  std::vector<double> p;
  for (const ObservableTest& t : out) p.push_back(t.p);
  const std::vector<double> holm = stats::HolmAdjust(p);
  const double m = static_cast<double>(out.size());
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].p_holm = holm[i];
    out[i].rejected = holm[i] < s_.alpha;
    // The joints' and ball's detectable rms at the family's first level.
    const MeasuredDataset* d = nullptr;
    for (size_t di : datasets) {
      if (plan_.datasets[di].name == out[i].dataset) d = &plan_.datasets[di];
    }
    if (d != nullptr && (d->kind == DataKind::kJoints || d->kind == DataKind::kBall) &&
        out[i].test.rfind("sum of squares", 0) == 0) {
      const size_t di = static_cast<size_t>(d - plan_.datasets.data());
      const DatasetNull& n = nulls.at(di);
      const auto k = static_cast<size_t>(std::find(n.channels.begin(), n.channels.end(),
                                                   out[i].observable.substr(0, out[i].observable.find(' '))) -
                                         n.channels.begin());
      const ChannelNull& cn = n.channel[k];
      const stats::ScaledChiSquare raw = stats::ScaledChiSquare::FromMoments(cn.ss_raw.mean, cn.ss_raw.var);
      const double rows = static_cast<double>(n.sigma.rows());
      out[i].mde = std::sqrt(std::max(0.0, raw.Quantile(1 - s_.alpha / m) - cn.ss_raw.mean) / rows) *
                   (d->kind == DataKind::kJoints ? kDegPerRad : 1.0);
    }
  }
  return out;
}

Eigen::VectorXd Workflow::FitResidual(const harness::EffectList& extra, int* evaluations) {
  std::vector<Eigen::VectorXd> parts;
  Eigen::Index size = 0;
  for (size_t di : fit_) {
    const DatasetComparison c = Compare(di, extra, s_.fit_kicks, s_.seed);
    parts.push_back(Whitened(di, c));
    size += parts.back().size();
  }
  Eigen::VectorXd e(size);
  Eigen::Index at = 0;
  for (const Eigen::VectorXd& p : parts) e.segment(at, p.size()) = p, at += p.size();
  if (evaluations != nullptr) ++*evaluations;
  return e;
}

// One candidate fitted: a grid over its search range, then Brent's method around the best
// point (one parameter) or BOBYQA from it (two); 95 % intervals from the profile likelihood
// (objective + 3.84) or, for two parameters, the Gauss-Newton covariance.
CandidateFit Workflow::Fit(const harness::EffectInfo& e, const std::vector<std::string>& joints, bool quick,
                           const std::vector<double>& start) {
  CandidateFit f;
  f.effect = e.name;
  const std::vector<SearchParam> sp = SearchParams(e);
  for (const SearchParam& p : sp) f.params.push_back(e.name == "field_slope" ? (p.index == 0 ? "downhill_x_deg" : "downhill_y_deg") : e.params[p.index].name);
  const auto objective = [&](const std::vector<double>& x) {
    return FitResidual({Setting(e, sp, x, joints)}, &f.evaluations).squaredNorm();
  };
  std::vector<double> best;
  double best_obj = INFINITY;
  if (sp.size() == 1) {
    const SearchParam& p = sp[0];
    std::vector<double> grid;
    if (p.integer) {
      for (double v = p.lo; v <= p.hi; v += 1) grid.push_back(v);
    } else if (quick && !start.empty()) {
      const double w = 0.2 * (p.hi - p.lo), c = std::clamp(start[0], p.lo + w, p.hi - w);
      grid = {c - w, c, c + w};
    } else {
      for (int i = 0; i <= 6; ++i) grid.push_back(p.lo + (p.hi - p.lo) * i / 6);
    }
    std::vector<double> values;
    for (double g : grid) values.push_back(objective({g}));
    const size_t i = static_cast<size_t>(std::min_element(values.begin(), values.end()) - values.begin());
    best = {grid[i]}, best_obj = values[i];
    if (!p.integer) {
      const double a = grid[i == 0 ? 0 : i - 1], b = grid[std::min(i + 1, grid.size() - 1)];
      boost::uintmax_t iterations = quick ? 5 : 10;
      const auto m = boost::math::tools::brent_find_minima([&](double x) { return objective({x}); }, a, b, 20, iterations);
      if (m.second < best_obj) best = {m.first}, best_obj = m.second;
    }
    // Profile interval: where the objective rises by 3.84 on each side.
    const double level = best_obj + 3.84;
    std::array<double, 2> ci = {best[0], best[0]};
    if (p.integer) {
      for (size_t k = 0; k < grid.size(); ++k) {
        if (values[k] <= level) ci[0] = std::min(ci[0], grid[k]), ci[1] = std::max(ci[1], grid[k]);
      }
    } else {
      for (int side = 0; side < 2; ++side) {
        const double end = side == 0 ? p.lo : p.hi;
        double inside = best[0], outside = end;
        if (objective({end}) <= level) {
          ci[side] = end;  // the interval reaches the search range's end
          continue;
        }
        for (int it = 0; it < (quick ? 3 : 6); ++it) {
          const double mid = 0.5 * (inside + outside);
          (objective({mid}) <= level ? inside : outside) = mid;
        }
        ci[side] = 0.5 * (inside + outside);
      }
    }
    f.ci = {ci};
  } else {
    // A coarse grid (quick: the screen's prediction alone), then BOBYQA within the box.
    const int n = 4;
    if (quick && !start.empty()) {
      best = {std::clamp(start[0], sp[0].lo, sp[0].hi), std::clamp(start[1], sp[1].lo, sp[1].hi)};
      best_obj = objective(best);
    } else {
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          const std::vector<double> x = {sp[0].lo + (sp[0].hi - sp[0].lo) * i / n, sp[1].lo + (sp[1].hi - sp[1].lo) * j / n};
          const double v = objective(x);
          if (v < best_obj) best = x, best_obj = v;
        }
      }
    }
    nlopt::opt opt(nlopt::LN_BOBYQA, 2);
    opt.set_lower_bounds({sp[0].lo, sp[1].lo});
    opt.set_upper_bounds({sp[0].hi, sp[1].hi});
    opt.set_maxeval(quick ? 12 : 40);
    opt.set_xtol_abs(1e-4 * (sp[0].hi - sp[0].lo));
    opt.set_initial_step((sp[0].hi - sp[0].lo) / (2.0 * n));
    std::vector<double> x = best;
    double v = best_obj;
    std::function<double(const std::vector<double>&)> fn = objective;
    opt.set_min_objective(
        [](unsigned, const double* xx, double*, void* data) {
          return (*static_cast<std::function<double(const std::vector<double>&)>*>(data))({xx[0], xx[1]});
        },
        &fn);
    try {
      opt.optimize(x, v);
      if (v < best_obj) best = x, best_obj = v;
    } catch (const std::exception&) {
      // BOBYQA's roundoff stop: keep the best point seen.
    }
    // Gauss-Newton covariance (J^T J)^-1 from central differences of the whitened residual.
    Eigen::MatrixXd J;
    for (int k = 0; k < 2; ++k) {
      const double h = 0.05 * (sp[k].hi - sp[k].lo);
      std::vector<double> xp = best, xm = best;
      xp[k] += h, xm[k] -= h;
      const Eigen::VectorXd d = (FitResidual({Setting(e, sp, xp, joints)}, &f.evaluations) -
                                 FitResidual({Setting(e, sp, xm, joints)}, &f.evaluations)) / (2 * h);
      if (J.size() == 0) J.resize(d.size(), 2);
      J.col(k) = d;
    }
    const Eigen::Matrix2d cov = (J.transpose() * J + 1e-12 * Eigen::Matrix2d::Identity()).inverse();
    for (int k = 0; k < 2; ++k) {
      const double half = 1.96 * std::sqrt(std::max(0.0, cov(k, k)));
      f.ci.push_back({best[k] - half, best[k] + half});
    }
  }
  f.values = best;
  f.objective = best_obj;
  f.aic = best_obj + 2.0 * static_cast<double>(sp.size());
  f.setting = Setting(e, sp, best, joints);
  return f;
}

// Kick data: each candidate probed once at the far end of its range, the objective along the
// line from the model predicted by linearising the whitened residual; the best `refine` are fitted.
void Workflow::Screen(std::vector<CandidateFit>* fits, const std::vector<const harness::EffectInfo*>& effects,
                      const std::vector<std::string>& joints) {
  int evaluations = 0;
  const Eigen::VectorXd e0 = FitResidual({}, &evaluations);
  struct Probe {
    const harness::EffectInfo* effect;
    double predicted;
    std::vector<double> start;  // the predicted optimum
  };
  std::vector<Probe> probes;
  for (const harness::EffectInfo* e : effects) {
    const std::vector<SearchParam> sp = SearchParams(*e);
    Eigen::MatrixXd J(e0.size(), static_cast<Eigen::Index>(sp.size()));
    std::vector<double> off;
    for (const SearchParam& p : sp) off.push_back(e->name == "field_slope" ? 0.0 : e->params[p.index].off);
    for (size_t k = 0; k < sp.size(); ++k) {
      std::vector<double> x = off;
      x[k] = std::abs(sp[k].hi - off[k]) >= std::abs(sp[k].lo - off[k]) ? sp[k].hi : sp[k].lo;
      J.col(static_cast<Eigen::Index>(k)) =
          (FitResidual({Setting(*e, sp, x, joints)}, &evaluations) - e0) / (x[k] - off[k]);
    }
    // Least squares step, clamped to the search box.
    Eigen::VectorXd step = (J.transpose() * J + 1e-12 * Eigen::MatrixXd::Identity(J.cols(), J.cols())).ldlt().solve(-J.transpose() * e0);
    for (size_t k = 0; k < sp.size(); ++k) step[k] = std::clamp(off[k] + step[k], sp[k].lo, sp[k].hi) - off[k];
    std::vector<double> start;
    for (size_t k = 0; k < sp.size(); ++k) start.push_back(off[k] + step[k]);
    probes.push_back({e, (e0 + J * step).squaredNorm() + 2.0 * static_cast<double>(sp.size()), start});
    Say("name: screened " + e->name + StringPrintf(" (predicted AIC %.1f)", probes.back().predicted));
  }
  std::sort(probes.begin(), probes.end(), [](const Probe& a, const Probe& b) { return a.predicted < b.predicted; });
  for (size_t i = 0; i < probes.size(); ++i) {
    if (i < static_cast<size_t>(s_.refine)) {
      Say("name: fitting " + probes[i].effect->name);
      fits->push_back(Fit(*probes[i].effect, joints, true, probes[i].start));
    } else {
      CandidateFit f;
      f.effect = probes[i].effect->name;
      f.aic = probes[i].predicted;
      f.objective = f.aic - 2.0 * static_cast<double>(SearchParams(*probes[i].effect).size());
      f.screened_out = true;
      fits->push_back(f);
    }
  }
  if (!fits->empty()) fits->front().evaluations += evaluations;
}

ShrinkResult Workflow::Shrink(size_t di, const harness::EffectList& overlay) {
  const MeasuredDataset& d = plan_.datasets[di];
  ShrinkResult s;
  s.dataset = d.name;
  const uint64_t seed = harness::DeriveSeed(s_.seed, 2);  // a seed neither Find nor the fits used
  s.before = Compare(di, {}, s_.check_kicks, seed);
  s.after = Compare(di, overlay, s_.check_kicks, seed);
  const Eigen::VectorXd eb = Whitened(di, s.before), ea = Whitened(di, s.after);
  const double null = NullObjective(di);
  s.excess_before = eb.squaredNorm() - null;
  s.excess_after = ea.squaredNorm() - null;
  s.shrink = s.excess_before > 0 ? 1.0 - s.excess_after / s.excess_before : NAN;
  // Physical gaps.
  if (d.kind == DataKind::kJoints || d.kind == DataKind::kBall) {
    const double scale = d.kind == DataKind::kJoints ? kDegPerRad : 1.0;
    s.unit = d.kind == DataKind::kJoints ? "deg rms" : "m rms";
    s.gap_before = std::sqrt(s.before.residual.squaredNorm() / static_cast<double>(s.before.residual.size())) * scale;
    s.gap_after = std::sqrt(s.after.residual.squaredNorm() / static_cast<double>(s.after.residual.size())) * scale;
  } else {
    s.unit = "m (mean location)";
    for (size_t k = 0; k < d.conditions.size(); ++k) {
      const Eigen::Vector2d m = d.kind == DataKind::kKicks ? MeanOf(MeasuredRest(d, d.conditions[k])) : AggregateMean(d, d.conditions[k]);
      s.gap_before += (m - MeanOf(s.before.sim_rest[k])).norm() / static_cast<double>(d.conditions.size());
      s.gap_after += (m - MeanOf(s.after.sim_rest[k])).norm() / static_cast<double>(d.conditions.size());
    }
  }
  // Bootstrap interval of the shrink: moving blocks of samples (joints, ball), the measured
  // kicks resampled within conditions (kicks), the measured means redrawn (aggregates).
  std::mt19937_64 rng(harness::DeriveSeed(s_.seed, 3 + di));
  std::vector<double> boot;
  if (d.kind == DataKind::kJoints || d.kind == DataKind::kBall) {
    const Eigen::Index rows = s.before.residual.rows(), cols = s.before.residual.cols();
    const Eigen::Map<const Eigen::MatrixXd> wb(eb.data(), rows, cols), wa(ea.data(), rows, cols);
    const Eigen::VectorXd rb = wb.rowwise().squaredNorm(), ra = wa.rowwise().squaredNorm();
    const Eigen::Index block = std::max<Eigen::Index>(1, std::min<Eigen::Index>(50, rows / 4));
    std::uniform_int_distribution<Eigen::Index> start(0, rows - block);
    for (int b = 0; b < 1000; ++b) {
      double sb = 0, sa = 0;
      for (Eigen::Index filled = 0; filled < rows; filled += block) {
        const Eigen::Index at = start(rng), len = std::min(block, rows - filled);
        sb += rb.segment(at, len).sum(), sa += ra.segment(at, len).sum();
      }
      if (sb - null > 0) boot.push_back(1.0 - (sa - null) / (sb - null));
    }
  } else if (d.kind == DataKind::kKicks) {
    MeasuredDataset copy = d;
    for (int b = 0; b < 500; ++b) {
      copy.kicks.clear();
      for (const std::string& c : d.conditions) {
        const std::vector<Eigen::Vector2d> m = MeasuredRest(d, c);
        std::uniform_int_distribution<size_t> pick(0, m.size() - 1);
        for (size_t j = 0; j < m.size(); ++j) copy.kicks.push_back({c, m[pick(rng)]});
      }
      double xb = 0, xa = 0;
      for (size_t k = 0; k < d.conditions.size(); ++k) {
        const std::vector<Eigen::Vector2d> m = MeasuredRest(copy, d.conditions[k]);
        const Eigen::Matrix2d cov = kick_cov_[di][k] * (1.0 / static_cast<double>(m.size()) + 1.0 / s_.check_kicks);
        const Eigen::LLT<Eigen::Matrix2d> llt(cov);
        const Eigen::Vector2d gb = MeanOf(m) - MeanOf(s.before.sim_rest[k]), ga = MeanOf(m) - MeanOf(s.after.sim_rest[k]);
        xb += gb.dot(llt.solve(gb)), xa += ga.dot(llt.solve(ga));
      }
      if (xb - null > 0) boot.push_back(1.0 - (xa - null) / (xb - null));
    }
  } else {
    std::normal_distribution<double> normal;
    for (int b = 0; b < 500; ++b) {
      double xb = 0, xa = 0;
      for (size_t k = 0; k < d.conditions.size(); ++k) {
        const Eigen::Matrix2d cov_m = CovarianceOf(s.before.sim_rest[k]) / kAggregateKicks;
        const Eigen::Vector2d m = AggregateMean(d, d.conditions[k]) +
                                  Eigen::Matrix2d(cov_m.llt().matrixL()) * Eigen::Vector2d(normal(rng), normal(rng));
        const Eigen::Matrix2d cov = aggregate_cov_.at(di * 1000 + k) * (1.0 / kAggregateKicks + 1.0 / s_.check_kicks);
        const Eigen::LLT<Eigen::Matrix2d> llt(cov);
        const Eigen::Vector2d gb = m - MeanOf(s.before.sim_rest[k]), ga = m - MeanOf(s.after.sim_rest[k]);
        xb += gb.dot(llt.solve(gb)), xa += ga.dot(llt.solve(ga));
      }
      if (xb - null > 0) boot.push_back(1.0 - (xa - null) / (xb - null));
    }
  }
  if (boot.size() >= 20) {
    std::sort(boot.begin(), boot.end());
    s.shrink_ci = {boot[static_cast<size_t>(0.025 * (boot.size() - 1))], boot[static_cast<size_t>(0.975 * (boot.size() - 1))]};
  } else {
    s.shrink_ci = {NAN, NAN};
  }
  return s;
}

// What would separate two effects the data cannot tell apart.
std::string SeparatingMeasurement(const std::string& a, const std::string& b, const DiscrepancyPlan& plan) {
  const auto pair = [&](const char* x, const char* y) { return (a == x && b == y) || (a == y && b == x); };
  if (pair("command_delay", "command_lag")) {
    return "step responses sampled faster than the 10 ms control cycle, or a sine sweep: a delay shifts the phase in "
           "proportion to frequency at full gain, a lag bends the phase and lowers the gain";
  }
  if (pair("velocity_limit", "torque_limit")) {
    return "steps under load (the standing rig, or larger steps against gravity): the torque limit shows where the joint "
           "is loaded, the speed limit where it moves fast unloaded";
  }
  if (pair("coulomb_friction", "backlash")) {
    return "small reversals at low speed and a standing-rig log: backlash moves nothing until the command crosses its band "
           "whatever the load, friction stalls below a torque and gravity preloads it";
  }
  const auto rolling = [](const std::string& x) { return x == "rolling_deceleration" || x == "rolling_drag" || x == "air_drag"; };
  if ((a == "field_slope" && rolling(b)) || (b == "field_slope" && rolling(a))) {
    return "ball tracks rolled in opposite directions: a slope speeds the ball one way and slows it the other, a "
           "rolling resistance slows it the same in every direction";
  }
  if (rolling(a) && rolling(b)) {
    return "ball tracks over a wider range of speeds (slow and fast rolls): a constant deceleration, one in proportion "
           "to speed and one to its square part ways as the speed changes";
  }
  const harness::EffectInfo* ea = harness::FindEffect(a);
  const harness::EffectInfo* eb = harness::FindEffect(b);
  for (DataKind k : {DataKind::kBall, DataKind::kJoints, DataKind::kKicks}) {
    MeasuredDataset probe;
    probe.kind = k;
    const bool sa = Shows(*ea, probe), sb = Shows(*eb, probe);
    const bool have = std::any_of(plan.datasets.begin(), plan.datasets.end(), [&](const MeasuredDataset& d) { return d.kind == k; });
    if (sa != sb && !have) {
      return std::string(k == DataKind::kBall ? "a ball track" : k == DataKind::kJoints ? "a joint log (step responses)" : "kick outcomes") +
             ": it shows " + (sa ? a : b) + " and not " + (sa ? b : a);
    }
  }
  return "more data of the kinds at hand (more kicks, conditions or steps), or a kind that shows one of them and not the other";
}

void Workflow::Run() {
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 0; i < plan_.datasets.size(); ++i) (plan_.datasets[i].holdout ? holdout_ : fit_).push_back(i);
  // The null samples and the measured covariances.
  kick_cov_.resize(plan_.datasets.size());
  for (size_t di = 0; di < plan_.datasets.size(); ++di) {
    const MeasuredDataset& d = plan_.datasets[di];
    if (d.kind == DataKind::kJoints || d.kind == DataKind::kBall) {
      Say("find: null samples of " + d.name + " (" + std::to_string(NullSamples(s_, d.kind)) + " replays)");
      null_[di] = BuildNull(di, {});
    } else if (d.kind == DataKind::kKicks) {
      for (const std::string& c : d.conditions) kick_cov_[di].push_back(CovarianceOf(MeasuredRest(d, c)));
    }
  }
  // 1. Find.
  const uint64_t check_seed = harness::DeriveSeed(s_.seed, 1);
  const auto compare_all = [&](const std::vector<size_t>& which, const harness::EffectList& extra) {
    std::vector<DatasetComparison> out;
    for (size_t di : which) {
      Say("find: replaying " + plan_.datasets[di].name);
      DatasetComparison c = Compare(di, extra, s_.check_kicks, check_seed);
      if (plan_.datasets[di].kind == DataKind::kAggregates) {
        for (size_t k = 0; k < c.sim_rest.size(); ++k) {
          if (!aggregate_cov_.count(di * 1000 + k)) aggregate_cov_[di * 1000 + k] = CovarianceOf(c.sim_rest[k]);
        }
      }
      Whiten(di, &c);
      out.push_back(std::move(c));
    }
    return out;
  };
  r_.fit_before = compare_all(fit_, {});
  r_.find = Tests(fit_, r_.fit_before);
  if (!holdout_.empty()) r_.find_holdout = Tests(holdout_, compare_all(holdout_, {}));
  const bool disagrees = std::any_of(r_.find.begin(), r_.find.end(), [](const ObservableTest& t) { return t.rejected; });
  if (!disagrees) {
    r_.verdict = Verdict::kNoMissingEffect;
    r_.summary = "no missing effect found: no test of the fitting data rejects agreement at family-wise alpha " +
                 Format("%g", s_.alpha) + " (the smallest gaps the data could have shown are in the Find table, column mde)";
    Finish(start);
    return;
  }
  // 2. Name. Candidates: effects that show in a disagreeing dataset; joint effects on the
  // joints whose residuals disagree (every joint when only kicks disagree).
  std::set<std::string> bad_datasets, bad_joints;
  for (const ObservableTest& t : r_.find) {
    if (!t.rejected) continue;
    bad_datasets.insert(t.dataset);
    for (size_t di : fit_) {
      if (plan_.datasets[di].name == t.dataset && plan_.datasets[di].kind == DataKind::kJoints) {
        bad_joints.insert(t.observable.substr(0, t.observable.find(' ')));
      }
    }
  }
  std::vector<std::string> joints(bad_joints.begin(), bad_joints.end());
  std::vector<const harness::EffectInfo*> effects;
  bool kicks = false;
  for (const harness::EffectInfo& e : harness::EffectLibrary()) {
    if (!s_.candidates.empty() && std::find(s_.candidates.begin(), s_.candidates.end(), e.name) == s_.candidates.end()) continue;
    bool shows = false;
    for (size_t di : fit_) {
      const MeasuredDataset& d = plan_.datasets[di];
      if (bad_datasets.count(d.name) && Shows(e, d)) shows = true;
      if (bad_datasets.count(d.name) && (d.kind == DataKind::kKicks || d.kind == DataKind::kAggregates)) kicks = true;
    }
    if (shows) effects.push_back(&e);
  }
  int base_evaluations = 0;
  const double base_objective = FitResidual({}, &base_evaluations).squaredNorm();
  std::vector<CandidateFit>& fits = r_.candidates;
  if (kicks) {
    Screen(&fits, effects, joints);
  } else {
    std::vector<CandidateFit> all(effects.size());
    tbb::parallel_for(size_t{0}, effects.size(), [&](size_t i) {
      Say("name: fitting " + effects[i]->name);
      all[i] = Fit(*effects[i], joints, false);
    });
    fits = std::move(all);
  }
  for (CandidateFit& f : fits) f.improvement = base_objective - f.objective;
  std::stable_sort(fits.begin(), fits.end(), [](const CandidateFit& a, const CandidateFit& b) {
    if (a.screened_out != b.screened_out) return !a.screened_out;
    return a.aic < b.aic;
  });
  if (fits.empty()) {
    r_.verdict = Verdict::kUnexplained;
    r_.summary = "unexplained structure remains: no effect of the candidates can show in the disagreeing data";
    Finish(start);
    return;
  }
  // Does the best explain the fitting data? Find again with it (the check seed).
  // The null of each log and track is rebuilt under the model with the candidate: its noise is
  // what the data would show if the candidate were the truth.
  const auto explains = [&](CandidateFit* f) {
    Say("name: checking " + f->effect + " on the fitting data");
    std::map<size_t, DatasetNull> nulls;
    for (size_t di : fit_) {
      const DataKind k = plan_.datasets[di].kind;
      if (k == DataKind::kJoints || k == DataKind::kBall) nulls[di] = BuildNull(di, {f->setting});
    }
    const std::vector<ObservableTest> t = Tests(fit_, compare_all(fit_, {f->setting}), &nulls);
    // The gap tests decide; the whiteness tests stay diagnostics here: on quantised encoders
    // they see a fitted parameter's last fraction of a percent, not a missing effect.
    f->explains = std::none_of(t.begin(), t.end(),
                               [](const ObservableTest& x) { return x.rejected && x.test.rfind("Ljung-Box", 0) != 0; });
    return t;
  };
  CandidateFit& best = fits[0];
  r_.after_fit = explains(&best);
  const double significant = stats::ChiSquareQuantile(1 - s_.alpha, static_cast<double>(best.values.size()));
  r_.named = best.effect;
  if (best.improvement < significant) {
    r_.verdict = Verdict::kUnexplained;
    r_.summary = "unexplained structure remains: the best candidate, " + best.effect + ", improves the fit by " +
                 Format("%.3g", best.improvement) + " (less than chi^2 " + Format("%.3g", significant) + ")";
  } else if (!best.explains) {
    r_.verdict = Verdict::kUnexplained;
    r_.summary = "unexplained structure remains: the best candidate, " + best.effect +
                 ", improves the fit but leaves tests of the fitting data rejected";
    r_.overlay = {best.setting};
  } else if (fits.size() > 1 && !fits[1].screened_out && fits[1].aic - best.aic < s_.ambiguity_aic) {
    r_.verdict = Verdict::kAmbiguous;
    r_.rival = fits[1].effect;
    explains(&fits[1]);
    r_.separating_measurement = SeparatingMeasurement(best.effect, fits[1].effect, plan_);
    r_.summary = "ambiguous between " + best.effect + " and " + fits[1].effect + " (AIC " + Format("%.1f", best.aic) +
                 " vs " + Format("%.1f", fits[1].aic) + "); what would separate them: " + r_.separating_measurement;
    r_.overlay = {best.setting};
  } else {
    r_.verdict = Verdict::kNamed;
    r_.summary = "named " + best.effect + ": AIC " + Format("%.1f", best.aic) + " against " +
                 (fits.size() > 1 ? Format("%.1f", fits[1].aic) + " for " + fits[1].effect : std::string("no rival")) +
                 ", and with it no test of the fitting data rejects";
    r_.overlay = {best.setting};
  }
  // 4. Show, on the held-out data.
  if (!r_.overlay.empty()) {
    for (size_t di : holdout_) {
      Say("show: " + plan_.datasets[di].name + " before and after");
      r_.shrink.push_back(Shrink(di, r_.overlay));
    }
  }
  Finish(start);
}

void Workflow::Finish(std::chrono::steady_clock::time_point start) {
  r_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r_.simulated_kicks = kicks_, r_.simulated_logs = logs_, r_.simulated_tracks = tracks_;
}

}  // namespace

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kNoMissingEffect: return "no missing effect";
    case Verdict::kNamed: return "named";
    case Verdict::kAmbiguous: return "ambiguous";
    case Verdict::kUnexplained: return "unexplained";
  }
  return "?";
}

DiscrepancyResult RunDiscrepancy(const robot_model::RobotModel& model, const DiscrepancyPlan& plan,
                                 const Executor& executor, const DiscrepancyProgress& progress) {
  DiscrepancyResult r;
  Workflow(model, plan, executor, progress, &r).Run();
  return r;
}

std::unique_ptr<TrialSource> DiscrepancyTrialSource(const DiscrepancyPlan& plan, const robot_model::RobotModel& model,
                                                    const std::string& robot_sidecar) {
  nlohmann::json datasets = nlohmann::json::array();
  for (const MeasuredDataset& d : plan.datasets) {
    nlohmann::json j = {{"name", d.name}, {"file_hash", ContentHash(ReadFileOrThrow(d.file, "dataset " + d.name))}};
    if (d.kind == DataKind::kKicks || d.kind == DataKind::kAggregates) j["suite"] = SuiteManifest(d.suite, robot_sidecar);
    datasets.push_back(std::move(j));
  }
  const nlohmann::json fingerprint = {
      {"plan_hash", ContentHash(ReadFileOrThrow(plan.path, "measured-data plan"))},
      {"model_effects", EffectsJson(plan.model_effects)},
      {"datasets", datasets},
      {"binary", ConditionsManifest({}, robot_sidecar)}};
  return ConditionTrialSource(model, fingerprint.dump(), [plan](const std::string& name) {
    const SimConditionKey key = ParseSimConditionName(name);
    if (key.dataset >= plan.datasets.size()) {
      throw std::invalid_argument("discrepancy workflow: simulated condition '" + name + "' names dataset " +
                                  std::to_string(key.dataset) + " of " + std::to_string(plan.datasets.size()));
    }
    return NamedCondition{SimCondition(plan, key.dataset, key.condition, key.extra, key.seed), key.seed};
  });
}

}  // namespace kickbench::engine
