#include "engine/replay.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/condition.h"
#include "engine/runner.h"
#include "engine/files.h"
#include "harness/joint_drive.h"
#include "harness/standing_sim.h"
#include "plotting/figure.h"
#include "stats/csv_writer.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;

constexpr double kDegPerRad = 180.0 / M_PI;

nlohmann::json ResidualsJson(const std::vector<ChannelResidual>& residuals) {
  nlohmann::json out = nlohmann::json::array();
  for (const ChannelResidual& r : residuals) {
    out.push_back({{"channel", r.channel}, {"unit", r.unit}, {"n", r.n}, {"mean", r.mean}, {"rms", r.rms},
                   {"max_abs", r.max_abs}});
  }
  return out;
}

std::string ResidualsCsv(const std::vector<ChannelResidual>& residuals) {
  stats::CsvWriter csv;
  for (const ChannelResidual& r : residuals) {
    csv.Text("channel", r.channel);
    csv.Text("unit", r.unit);
    csv.Integer("n", r.n);
    csv.Number("mean", r.mean);
    csv.Number("rms", r.rms);
    csv.Number("max_abs", r.max_abs);
    csv.EndRow();
  }
  return csv.str();
}

void WriteCommon(const std::string& dir, const std::vector<ChannelResidual>& residuals, nlohmann::json context,
                 const nlohmann::json& extra) {
  WriteFileAtomically(dir + "/residuals.csv", ResidualsCsv(residuals));
  nlohmann::json doc = {{"context", std::move(context)}, {"residuals", ResidualsJson(residuals)}};
  for (const auto& [k, v] : extra.items()) doc[k] = v;
  WriteFileAtomically(dir + "/replay.json", doc.dump(2) + "\n");
}

std::vector<double> ToVector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

ChannelResidual Residual(const std::string& channel, const std::string& unit, const Eigen::VectorXd& measured,
                         const Eigen::VectorXd& simulated) {
  ChannelResidual r;
  r.channel = channel;
  r.unit = unit;
  const Eigen::VectorXd e = measured - simulated;
  r.n = static_cast<int>(e.size());
  if (r.n == 0) return r;
  r.mean = e.mean();
  r.rms = std::sqrt(e.squaredNorm() / r.n);
  r.max_abs = e.cwiseAbs().maxCoeff();
  return r;
}

Eigen::MatrixXd SimulateJointLog(const robot_model::RobotModel& model, const JointLog& log, harness::WorldConfig world,
                                 std::optional<uint64_t> noise_seed) {
  world.sensor_noise = noise_seed.has_value();
  harness::JointDriveOptions o;
  o.suspended = log.rig == Rig::kSuspended;
  o.world = world;
  if (noise_seed) o.seed = *noise_seed;
  std::vector<int> index;
  for (const std::string& j : log.joints) index.push_back(model.JointIndex(j));
  std::vector<Eigen::VectorXd> commands;
  for (int i = 0; i < log.t.size(); ++i) {
    Eigen::VectorXd q = model.Pose("stand");
    for (size_t j = 0; j < index.size(); ++j) q[index[j]] = log.cmd(i, j);
    commands.push_back(q);
  }
  const std::vector<Eigen::VectorXd> readings = harness::DriveJoints(model, o, commands);
  Eigen::MatrixXd sim(log.t.size(), index.size());
  for (int i = 0; i < log.t.size(); ++i) {
    for (size_t j = 0; j < index.size(); ++j) sim(i, j) = readings[i][index[j]];
  }
  return sim;
}

JointReplay ReplayJoints(const robot_model::RobotModel& model, const JointLog& log, harness::WorldConfig world) {
  JointReplay r;
  r.log = log;
  r.sim = SimulateJointLog(model, log, world);
  const size_t joints = log.joints.size();
  double sum = 0;
  for (size_t j = 0; j < joints; ++j) {
    r.residuals.push_back(Residual("meas_" + log.joints[j] + "_rad", "rad", log.meas.col(j), r.sim.col(j)));
    sum += (log.meas.col(j) - r.sim.col(j)).squaredNorm();
  }
  r.rms_rad = std::sqrt(sum / static_cast<double>(log.meas.size()));
  return r;
}

BallReplay ReplayBall(const robot_model::RobotModel& model, const BallTrack& track, harness::WorldConfig world,
                      int fit_samples, bool sliding) {
  const int n = std::min<int>(std::max(2, fit_samples), static_cast<int>(track.t.size()));
  // Least-squares line p = p0 + v (t - t0) through the first n samples: the start point and
  // the heading.
  const double t0 = track.t[0];
  Eigen::MatrixXd A(n, 2);
  for (int i = 0; i < n; ++i) A.row(i) << 1.0, track.t[i] - t0;
  const Eigen::MatrixXd coef = A.colPivHouseholderQr().solve(track.p.topRows(n));  // 2 x 2
  BallReplay r;
  r.track = track;
  r.p_Launch = coef.row(0).transpose();
  const Eigen::Vector2d v_line = coef.row(1).transpose();
  const double heading = std::atan2(v_line.y(), v_line.x());
  const double period = model.actuation().control_period;
  // The simulated track at the logged times (linearly between the 10 ms samples), from a
  // launch at `speed`, up to sample `last`.
  const auto simulate = [&](double speed, int last) {
    harness::StandingSimOptions o;
    o.with_robot = false;
    o.world = world;
    o.world.sensor_noise = false;
    o.p_WBall = r.p_Launch;
    o.ball_speed = speed;
    o.ball_heading = heading;
    o.ball_sliding = sliding;
    o.duration = std::ceil((track.t[last] - t0) / period + 1) * period;
    const harness::StandingSimResult sim = harness::RunStandingSim(model, o);
    Eigen::MatrixXd p(last + 1, 2);
    for (int i = 0; i <= last; ++i) {
      const double t = track.t[i] - t0;
      const size_t k = std::min(sim.samples.size() - 2, static_cast<size_t>(std::max(0.0, std::floor(t / period))));
      const double a = std::clamp((t - sim.samples[k].time) / (sim.samples[k + 1].time - sim.samples[k].time), 0.0, 1.0);
      p.row(i) = ((1 - a) * sim.samples[k].ball.p_WBall + a * sim.samples[k + 1].ball.p_WBall).head<2>().transpose();
    }
    return p;
  };
  // The launch speed whose simulated positions fit the first n samples best (a sliding ball
  // slows fast at first, so the line's slope is not its launch speed): golden-section search.
  // The start point moves with the speed: for each speed the shift that fits best (the ball
  // alone on the field is translation-invariant) is the mean residual.
  const auto shift = [&](double speed) {
    return Eigen::Vector2d((track.p.topRows(n) - simulate(speed, n - 1)).colwise().mean().transpose());
  };
  const auto cost = [&](double speed) {
    const Eigen::MatrixXd e = track.p.topRows(n) - simulate(speed, n - 1);
    return (e.rowwise() - e.colwise().mean()).squaredNorm();
  };
  double lo = 0.5 * v_line.norm(), hi = 2.0 * v_line.norm() + 0.01;
  const double g = (std::sqrt(5.0) - 1) / 2;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = cost(x1), f2 = cost(x2);
  for (int it = 0; it < 30 && hi - lo > 1e-4; ++it) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = cost(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = cost(x2);
    }
  }
  const double speed = 0.5 * (lo + hi);
  r.p_Launch += shift(speed);
  r.v_Launch = speed * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  r.sim = simulate(speed, static_cast<int>(track.t.size()) - 1);
  r.residuals.push_back(Residual("ball_x_m", "m", track.p.col(0), r.sim.col(0)));
  r.residuals.push_back(Residual("ball_y_m", "m", track.p.col(1), r.sim.col(1)));
  r.final_error_m = (track.p.bottomRows(1) - r.sim.bottomRows(1)).norm();
  return r;
}

KickReplay ReplayKicks(const robot_model::RobotModel& model, const Suite& suite, const std::vector<MeasuredKick>& kicks,
                       const harness::EffectList& extra, const std::string& extra_source, const Executor& executor) {
  KickReplay out;
  std::vector<std::string> names;
  for (const MeasuredKick& k : kicks) {
    if (std::find(names.begin(), names.end(), k.condition) == names.end()) names.push_back(k.condition);
  }
  const SuiteSetups setups(suite, model);  // the robots the suite asks for (mirror-symmetric, its own)
  for (const std::string& name : names) {
    const auto it = std::find_if(suite.conditions.begin(), suite.conditions.end(),
                                 [&](const SuiteCondition& c) { return c.condition.name == name; });
    if (it == suite.conditions.end()) {
      throw std::invalid_argument("kick outcomes: condition '" + name + "': expected a condition of suite " + suite.path +
                                  ", got none of that name");
    }
    const KickCondition c = WithExtraEffects(it->condition, extra, extra_source);
    KickReplayCondition rc;
    rc.condition = name;
    std::vector<double> measured_distance;
    const Eigen::Vector2d nominal = setups.setup(c).Spec(c, suite.seed, 0).p_WBall;
    for (const MeasuredKick& k : kicks) {
      if (k.condition != name) continue;
      rc.measured_rest.push_back(k.p_Rest);
      measured_distance.push_back((k.p_Rest - (k.has_start ? k.p_Start : nominal)).norm());
      rc.measured_falls += k.has_fell && k.fell;
    }
    rc.n = static_cast<int>(rc.measured_rest.size());
    const std::vector<harness::TrialOutcome> sim = RunCondition(setups.model(c), setups.setup(c), c, rc.n, suite.seed, executor);
    std::vector<double> simulated_distance;
    for (const harness::TrialOutcome& o : sim) {
      rc.simulated_rest.push_back(o.p_WBallRest);
      simulated_distance.push_back(o.distance_m);
      rc.simulated_falls += o.fell;
    }
    const auto mean_sd = [](const std::vector<double>& v, double* mean, double* sd) {
      const Eigen::Map<const Eigen::VectorXd> x(v.data(), static_cast<Eigen::Index>(v.size()));
      *mean = x.mean();
      *sd = x.size() > 1 ? std::sqrt((x.array() - *mean).square().sum() / static_cast<double>(x.size() - 1)) : 0.0;
    };
    mean_sd(measured_distance, &rc.measured_distance_m, &rc.measured_sd_m);
    mean_sd(simulated_distance, &rc.simulated_distance_m, &rc.simulated_sd_m);
    for (const Eigen::Vector2d& p : rc.measured_rest) rc.measured_mean += p / rc.n;
    for (const Eigen::Vector2d& p : rc.simulated_rest) rc.simulated_mean += p / rc.n;
    const auto one = [](double v) { return Eigen::VectorXd::Constant(1, v); };
    out.residuals.push_back(Residual(name + ":distance_m", "m", one(rc.measured_distance_m), one(rc.simulated_distance_m)));
    out.residuals.push_back(Residual(name + ":rest_x_m", "m", one(rc.measured_mean.x()), one(rc.simulated_mean.x())));
    out.residuals.push_back(Residual(name + ":rest_y_m", "m", one(rc.measured_mean.y()), one(rc.simulated_mean.y())));
    out.conditions.push_back(std::move(rc));
  }
  return out;
}

void WriteJointReplay(const std::string& dir, const JointReplay& r, const nlohmann::json& context) {
  fs::create_directories(dir);
  stats::CsvWriter csv;
  for (int i = 0; i < r.log.t.size(); ++i) {
    csv.Number("t_s", r.log.t[i], "%.3f");
    for (size_t j = 0; j < r.log.joints.size(); ++j) {
      csv.Number("cmd_" + r.log.joints[j] + "_rad", r.log.cmd(i, j), "%.6f");
      csv.Number("meas_" + r.log.joints[j] + "_rad", r.log.meas(i, j), "%.6f");
      csv.Number("sim_" + r.log.joints[j] + "_rad", r.sim(i, j), "%.6f");
    }
    csv.EndRow();
  }
  WriteFileAtomically(dir + "/replay.csv", csv.str());
  WriteCommon(dir, r.residuals, context, {{"rig", RigName(r.log.rig)}, {"rms_rad", r.rms_rad}});
  plotting::Figure f;
  f.title = "Joint log replay: logged (points) and simulated (lines) encoder readings";
  f.x_label = "t (s)";
  f.y_label = "joint angle (deg)";
  f.x_column = "t_s";
  f.y_column = "angle_deg";
  f.legend = "outside right top";
  f.width_px = 1200;
  for (size_t j = 0; j < r.log.joints.size(); ++j) {
    const std::string color = plotting::GradientColor(r.log.joints.size() > 1 ? double(j) / double(r.log.joints.size() - 1) : 0.0);
    std::vector<double> meas, sim;
    for (int i = 0; i < r.log.t.size(); ++i) {
      meas.push_back(r.log.meas(i, j) * kDegPerRad);
      sim.push_back(r.sim(i, j) * kDegPerRad);
    }
    plotting::Series& m = f.AddScatter(r.log.joints[j] + " logged", ToVector(r.log.t), meas);
    m.color = color;
    m.point_size = 0.4;
    f.AddLine(r.log.joints[j] + " simulated", ToVector(r.log.t), sim).color = color;
  }
  plotting::WriteFigure(f, fs::path(dir) / "replay_plot");
  // The residuals over time: where a missing effect shows.
  plotting::Figure e;
  e.title = "Joint log replay: residual, logged minus simulated encoder reading";
  e.x_label = "t (s)";
  e.y_label = "residual (deg)";
  e.x_column = "t_s";
  e.y_column = "residual_deg";
  e.legend = "outside right top";
  e.width_px = 1200;
  for (size_t j = 0; j < r.log.joints.size(); ++j) {
    std::vector<double> res;
    for (int i = 0; i < r.log.t.size(); ++i) res.push_back((r.log.meas(i, j) - r.sim(i, j)) * kDegPerRad);
    e.AddLine(r.log.joints[j], ToVector(r.log.t), res).color =
        plotting::GradientColor(r.log.joints.size() > 1 ? double(j) / double(r.log.joints.size() - 1) : 0.0);
  }
  plotting::WriteFigure(e, fs::path(dir) / "residual_plot");
}

void WriteBallReplay(const std::string& dir, const BallReplay& r, const nlohmann::json& context) {
  fs::create_directories(dir);
  stats::CsvWriter csv;
  for (int i = 0; i < r.track.t.size(); ++i) {
    csv.Number("t_s", r.track.t[i], "%.4f");
    csv.Number("meas_ball_x_m", r.track.p(i, 0), "%.4f");
    csv.Number("meas_ball_y_m", r.track.p(i, 1), "%.4f");
    csv.Number("sim_ball_x_m", r.sim(i, 0), "%.5f");
    csv.Number("sim_ball_y_m", r.sim(i, 1), "%.5f");
    csv.EndRow();
  }
  WriteFileAtomically(dir + "/replay.csv", csv.str());
  WriteCommon(dir, r.residuals, context,
              {{"launch", {{"p_m", {r.p_Launch.x(), r.p_Launch.y()}}, {"v_m_s", {r.v_Launch.x(), r.v_Launch.y()}}}},
               {"final_error_m", r.final_error_m}});
  plotting::Figure f;
  f.title = "Ball track replay: measured (points) and simulated (line)";
  f.x_label = "x (m)";
  f.y_label = "y (m)";
  f.x_column = "x_m";
  f.y_column = "y_m";
  f.equal_aspect = true;
  f.AddScatter("measured", ToVector(r.track.p.col(0)), ToVector(r.track.p.col(1)));
  f.AddLine("simulated", ToVector(r.sim.col(0)), ToVector(r.sim.col(1)));
  plotting::WriteFigure(f, fs::path(dir) / "replay_plot");
}

void WriteKickReplay(const std::string& dir, const KickReplay& r, const nlohmann::json& context) {
  fs::create_directories(dir);
  stats::CsvWriter csv;
  nlohmann::json conditions = nlohmann::json::array();
  plotting::Figure f;
  f.title = "Kick outcomes replay: measured (circles) and simulated (squares) rest positions";
  f.x_label = "x (m)";
  f.y_label = "y (m)";
  f.x_column = "x_m";
  f.y_column = "y_m";
  f.equal_aspect = true;
  f.legend = "outside right top";
  for (size_t i = 0; i < r.conditions.size(); ++i) {
    const KickReplayCondition& c = r.conditions[i];
    csv.Text("condition", c.condition);
    csv.Integer("n", c.n);
    csv.Number("measured_distance_m", c.measured_distance_m, "%.4f");
    csv.Number("simulated_distance_m", c.simulated_distance_m, "%.4f");
    csv.Number("measured_distance_sd_m", c.measured_sd_m, "%.4f");
    csv.Number("simulated_distance_sd_m", c.simulated_sd_m, "%.4f");
    csv.Number("measured_rest_x_m", c.measured_mean.x(), "%.4f");
    csv.Number("measured_rest_y_m", c.measured_mean.y(), "%.4f");
    csv.Number("simulated_rest_x_m", c.simulated_mean.x(), "%.4f");
    csv.Number("simulated_rest_y_m", c.simulated_mean.y(), "%.4f");
    csv.Integer("measured_falls", c.measured_falls);
    csv.Integer("simulated_falls", c.simulated_falls);
    csv.EndRow();
    conditions.push_back({{"condition", c.condition}, {"n", c.n}, {"measured_distance_m", c.measured_distance_m},
                          {"simulated_distance_m", c.simulated_distance_m}});
    const std::string color = plotting::GradientColor(r.conditions.size() > 1 ? double(i) / double(r.conditions.size() - 1) : 0.0);
    std::vector<double> mx, my, sx, sy;
    for (const Eigen::Vector2d& p : c.measured_rest) mx.push_back(p.x()), my.push_back(p.y());
    for (const Eigen::Vector2d& p : c.simulated_rest) sx.push_back(p.x()), sy.push_back(p.y());
    f.AddScatter(c.condition + " measured", mx, my).color = color;
    plotting::Series& s = f.AddScatter(c.condition + " simulated", sx, sy);
    s.color = color;
    s.point_type = 5;
  }
  WriteFileAtomically(dir + "/replay.csv", csv.str());
  WriteCommon(dir, r.residuals, context, {{"conditions", conditions}});
  plotting::WriteFigure(f, fs::path(dir) / "replay_plot");
}

std::string ResidualTable(const std::vector<ChannelResidual>& residuals) {
  std::string out = StringPrintf("%-28s %6s %12s %12s %12s\n", "channel (measured - sim)", "n", "mean", "rms", "max |e|");
  for (const ChannelResidual& r : residuals) {
    const bool rad = r.unit == "rad";
    const double s = rad ? kDegPerRad : 1.0;
    const char* unit = rad ? "deg" : r.unit.c_str();
    out += StringPrintf("%-28s %6d %8.4f %-3s %8.4f %-3s %8.4f %-3s\n", r.channel.c_str(), r.n, r.mean * s, unit,
                        r.rms * s, unit, r.max_abs * s, unit);
  }
  return out;
}

}  // namespace kickbench::engine
