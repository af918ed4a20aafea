// `kickbench sim`: the standing robot for a given time and a ball rolled at a given speed and
// direction; prints a summary and optionally writes a per-cycle CSV trace.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/effects_file.h"
#include "harness/standing_sim.h"
#include "robot_model/robot_model.h"

#include "text/echo.h"

namespace kickbench::apps {
namespace {

struct SimOptions {
  double duration_s = 10.0;
  uint64_t seed = 1;
  double ball_speed_m_s = 0.0;
  double ball_direction_deg = 0.0;
  std::string ball_start_m = "0.5,0";
  bool sliding = false;
  bool no_noise = false;
  double ball_deceleration_m_s2 = harness::BallParams{}.rolling_deceleration;
  std::string trace;
  std::string robot;
  std::string effects_file;
  bool json = false;
};

int RunSim(const SimOptions& o) {
  if (!(o.duration_s > 0) || o.duration_s > 3600) {
    throw std::invalid_argument("option --duration-s: expected a time in (0, 3600] s, got " +
                                text::Number(o.duration_s));
  }
  if (!(o.ball_speed_m_s >= 0) || o.ball_speed_m_s > 20) {
    throw std::invalid_argument("option --ball-speed-m-s: expected a speed in [0, 20] m/s, got " +
                                text::Number(o.ball_speed_m_s));
  }
  if (!(o.ball_deceleration_m_s2 >= 0) || o.ball_deceleration_m_s2 > 100) {
    throw std::invalid_argument("option --ball-deceleration-m-s2: expected a value in [0, 100], got " +
                                Format("%g", o.ball_deceleration_m_s2));
  }
  if (!std::isfinite(o.ball_direction_deg)) {
    throw std::invalid_argument("option --ball-direction-deg: expected a finite angle, got " +
                                Format("%g", o.ball_direction_deg));
  }
  const Eigen::Vector2d start = ParsePair("--ball-start-m", o.ball_start_m);
  if (start.cwiseAbs().maxCoeff() > 100) {
    throw std::invalid_argument("option --ball-start-m: expected a start within +-100 m, got " + text::Quote(o.ball_start_m));
  }
  WarnIfNotRelease();
  const robot_model::RobotModel model =
      LoadRobotOption(o.robot);
  harness::StandingSimOptions so;
  so.duration = o.duration_s;
  so.seed = o.seed;
  so.p_WBall = ParsePair("--ball-start-m", o.ball_start_m);
  so.ball_speed = o.ball_speed_m_s;
  so.ball_heading = o.ball_direction_deg * M_PI / 180.0;
  so.ball_sliding = o.sliding;
  so.world.sensor_noise = !o.no_noise;
  so.world.ball.rolling_deceleration = o.ball_deceleration_m_s2;
  harness::EffectList effects;
  if (!o.effects_file.empty()) {
    effects = engine::LoadEffectsFile(o.effects_file);
    harness::ApplyEffects(effects, o.effects_file, model, &so.world);  // after the options: the overlay wins
  }
  const harness::StandingSimResult r = harness::RunStandingSim(model, so);
  if (!o.trace.empty()) {
    std::ostringstream csv;
    harness::WriteStandingTraceCsv(model, r.samples, csv);
    WriteFileAtomically(o.trace, csv.str());
  }
  const auto& last = r.samples.back();
  const double rtf = o.duration_s / r.wall_time;
  nlohmann::json j = {
      {"context", ContextBlock(1, o.seed)},
      {"effects", engine::EffectsJson(effects)},
      {"duration_s", o.duration_s},
      {"fell", r.fell},
      {"fall_time_s", r.fall_time},
      {"torso_height_start_m", r.samples.front().p_WTorso.z()},
      {"torso_height_end_m", last.p_WTorso.z()},
      {"torso_height_change_after_0_5s_m", r.torso_height_change_after_0_5s},
      {"max_torso_tilt_after_0_5s_deg", r.max_tilt_after_0_5s * 180 / M_PI},
      {"ball_start_m", {so.p_WBall.x(), so.p_WBall.y()}},
      {"ball_end_m", {last.ball.p_WBall.x(), last.ball.p_WBall.y()}},
      {"ball_end_speed_m_s", last.ball.v_WBall.head<2>().norm()},
      {"ball_distance_m", r.ball.distance},
      {"ball_lateral_drift_m", r.ball.lateral_drift},
      {"ball_deceleration_m_s2", r.ball.deceleration},
      {"ball_stop_time_s", r.ball.stop_time},
      {"wall_time_s", r.wall_time},
      {"real_time_factor", rtf}};
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("simulated %.2f s in %.2f s wall (real-time factor %.1f)\n", o.duration_s, r.wall_time, rtf);
    std::printf("robot: %s", r.fell ? "FELL" : "standing");
    if (r.fell) std::printf(" at %.2f s", r.fall_time);
    std::printf("; torso height %.1f -> %.1f mm, change after 0.5 s %.3f mm, max tilt %.3f deg\n",
                r.samples.front().p_WTorso.z() * 1e3, last.p_WTorso.z() * 1e3,
                r.torso_height_change_after_0_5s * 1e3, r.max_tilt_after_0_5s * 180 / M_PI);
    std::printf("ball: (%.3f, %.3f) -> (%.3f, %.3f) m, distance %.3f m, lateral drift %.2f mm, "
                "deceleration %.4f m/s^2, %s\n",
                so.p_WBall.x(), so.p_WBall.y(), last.ball.p_WBall.x(), last.ball.p_WBall.y(),
                r.ball.distance, r.ball.lateral_drift * 1e3, r.ball.deceleration,
                r.ball.stop_time >= 0 ? ("at rest after " + std::to_string(r.ball.stop_time) + " s").c_str()
                                      : "still rolling");
    if (!o.trace.empty()) std::printf("trace: %s (%zu cycles)\n", o.trace.c_str(), r.samples.size());
  }
  return r.fell ? 1 : 0;
}

}  // namespace

void RegisterSimCommand(CLI::App& app, CommandRegistry& registry) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* sim = app.add_subcommand(
      "sim", "Run the standing robot and roll the ball; exit status 1 if the robot fell");
  sim->add_option("--duration-s", o->duration_s, "Simulated time")->capture_default_str();
  sim->add_option("--seed", o->seed, "Trial seed (sensor noise)")->capture_default_str()->check(SeedValidator());
  sim->add_option("--ball-speed-m-s", o->ball_speed_m_s, "Ball launch speed")->capture_default_str();
  sim->add_option("--ball-direction-deg", o->ball_direction_deg,
                  "Ball heading, from +x (forward) towards +y (left)")->capture_default_str();
  sim->add_option("--ball-start-m", o->ball_start_m, "Ball start 'x,y' on the field")->capture_default_str();
  sim->add_flag("--sliding", o->sliding, "Launch the ball without spin (it slides, then rolls)");
  sim->add_option("--ball-deceleration-m-s2", o->ball_deceleration_m_s2,
                  "Rolling resistance as a constant deceleration")->capture_default_str();
  sim->add_flag("--no-noise", o->no_noise, "Sensors without noise (quantisation only)");
  sim->add_option("--effects", o->effects_file, "Plant-effect overlay (TOML, docs/effects.md)");
  sim->add_option("--trace", o->trace, "Write a per-cycle CSV trace to this file");
  AddRobotOption(sim, &o->robot);
  sim->add_flag("--json", o->json, "Machine-readable summary on stdout");
  registry.Add(sim, [o] { return RunSim(*o); });
}

}  // namespace kickbench::apps
