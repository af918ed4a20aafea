#include "engine/trace.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "engine/files.h"
#include "kickstack/kick_engine.h"
#include "kickstack/kmc_kick.h"
#include "plotting/figure.h"
#include "robot_model/kinematics.h"
#include "stats/csv_writer.h"

namespace kickbench::engine {

namespace {

// What the trace figures need: the ZMP series (support-sole frame S) and the robot at every
// cycle after the start (for the key-frame strip: one panel per phase).
struct TraceData {
  struct Moment {
    std::string phase;
    double time = 0;
    std::vector<Eigen::Isometry3d> X_WLink;  // link poses
    Eigen::Vector3d p_WBall = Eigen::Vector3d::Zero();
    Eigen::Vector2d p_WZmp = Eigen::Vector2d::Zero();  // the ZMP estimate in W
    Eigen::Vector2d p_WCop = Eigen::Vector2d::Zero();
    bool pressed = false;  // floor force > 1 N: the centre of pressure exists
    bool contact = false;  // the ball touched the robot in this cycle
  };
  std::vector<double> t, ref_x, ref_y, est_x, est_y, cop_x, cop_y;
  std::vector<Moment> cycles;
  Eigen::Isometry3d X_SW = Eigen::Isometry3d::Identity();
  bool have_frame = false;

  void Record(const robot_model::RobotModel& model, const harness::SimWorld& world,
              const std::string& phase, const kickstack::KickEngineTrace& tr, double time) {
    if (phase == "settle" || phase == "start") return;
    const auto X = world.LinkPosesFromBullet();
    if (!have_frame) {
      // S: the support sole when the weight shift starts (the kick foot is the one that
      // is not under the ZMP target; take the sole nearer the estimate).
      const Eigen::Isometry3d L = robot_model::FramePose(model, X, model.FrameIndex("LSole"));
      const Eigen::Isometry3d R = robot_model::FramePose(model, X, model.FrameIndex("RSole"));
      const bool left_kick = tr.kick_foot.y() > 0;  // kick foot to the left of the support
      X_SW = (left_kick ? R : L).inverse();
      have_frame = true;
    }
    const harness::ContactSummary& contacts = world.last_cycle_contacts();
    const Eigen::Vector3d cop = X_SW * contacts.p_WCop;
    t.push_back(time);
    ref_x.push_back(tr.zmp_reference.x() * 1e3);
    ref_y.push_back(tr.zmp_reference.y() * 1e3);
    est_x.push_back(tr.zmp_estimate.x() * 1e3);
    est_y.push_back(tr.zmp_estimate.y() * 1e3);
    cop_x.push_back(cop.x() * 1e3);
    cop_y.push_back(cop.y() * 1e3);
    Moment m;
    m.phase = phase;
    m.time = time;
    m.X_WLink = X;
    m.p_WBall = world.ball_state().p_WBall;
    m.p_WZmp = (X_SW.inverse() * Eigen::Vector3d(tr.zmp_estimate.x(), tr.zmp_estimate.y(), 0)).head<2>();
    m.p_WCop = contacts.p_WCop.head<2>();
    m.pressed = contacts.floor_normal_force > 1.0;
    m.contact = contacts.ball_robot_link >= 0;
    cycles.push_back(std::move(m));
  }

  // One moment per phase, in time order: the middle cycle of each phase's first stretch, the
  // first ball contact for the phase it happens in, the first cycle of "done".
  std::vector<const Moment*> KeyFrames() const {
    std::vector<const Moment*> frames;
    size_t i = 0;
    while (i < cycles.size()) {
      size_t end = i;
      while (end < cycles.size() && cycles[end].phase == cycles[i].phase) ++end;
      bool seen = false;
      for (const Moment* f : frames) seen = seen || f->phase == cycles[i].phase;
      if (!seen) {
        const Moment* pick = &cycles[cycles[i].phase == "done" ? i : (i + end - 1) / 2];
        for (size_t k = i; k < end; ++k) {
          if (cycles[k].contact) {
            pick = &cycles[k];
            break;
          }
        }
        frames.push_back(pick);
      }
      i = end;
    }
    return frames;
  }
};

// 2-D convex hull (Andrew's monotone chain), closed (the first point repeated).
std::vector<Eigen::Vector2d> ClosedHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k);  // the last point is the first again
  return h;
}

// One key frame of the strip: every collision shape's outline (the convex hull of its edge
// points projected on the view plane; spheres as circles), the ball to scale, the floor, the
// support polygon's extent on the floor (the sole corners within 4 mm of it) and the ZMP
// estimate and centre of pressure as marks on the floor. View axes: h_axis 0 (side, x-z) or 1
// (front, y-z); `offset` shifts the panel along h so that its support lies at the panel centre.
void AddKeyFrame(const robot_model::RobotModel& model, const TraceData::Moment& m, int h_axis, double offset,
                 double panel_centre, double panel_width, const std::string& color, bool first, plotting::Figure* fig) {
  std::vector<double> xs, ys;
  const auto outline = [&](const std::vector<Eigen::Vector2d>& pts) {
    for (const Eigen::Vector2d& q : ClosedHull(pts)) {
      xs.push_back(q.x() + offset);
      ys.push_back(q.y());
    }
    xs.push_back(NAN);
    ys.push_back(NAN);
  };
  const auto circle = [&](const Eigen::Vector3d& c, double r) {
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 32; ++i) {
      const double a = 2 * M_PI * i / 32;
      pts.emplace_back(c[h_axis] + r * std::cos(a), c.z() + r * std::sin(a));
    }
    return pts;
  };
  std::vector<double> support;
  for (int l = 0; l < model.num_links(); ++l) {
    for (const robot_model::CollisionShape& s : model.links()[l].collisions) {
      const Eigen::Isometry3d X_WS = m.X_WLink[l] * s.X_LS;
      if (s.type == robot_model::CollisionShape::Type::kSphere) {
        outline(circle(X_WS.translation(), s.radius));
        continue;
      }
      std::vector<Eigen::Vector2d> pts;
      for (const Eigen::Vector3d& e : robot_model::ShapeEdgePoints(s, 16)) {
        const Eigen::Vector3d p = X_WS * e;
        pts.emplace_back(p[h_axis], p.z());
        if (s.TouchesFloor() && s.type == robot_model::CollisionShape::Type::kBox && p.z() < 0.004) support.push_back(p[h_axis]);
      }
      outline(pts);
    }
  }
  char label[96];
  std::snprintf(label, sizeof label, "%s (%.2f s)", m.phase.c_str(), m.time);
  plotting::Series& robot = fig->AddLine(label, xs, ys);
  robot.color = color;
  robot.line_width = 1.2;
  if (!support.empty()) {
    const auto [lo, hi] = std::minmax_element(support.begin(), support.end());
    plotting::Series& sp = fig->AddLine(first ? "support polygon (extent on the floor)" : "", {*lo + offset, *hi + offset}, {0.0, 0.0});
    sp.color = "#c8a000";
    sp.line_width = 6;
  }
  plotting::Series& zmp = fig->AddScatter(first ? "ZMP estimate" : "", {m.p_WZmp[h_axis] + offset}, {0.0});
  zmp.color = "#e000e0";
  zmp.point_type = 9;  // filled triangle
  zmp.point_size = 1.4;
  if (m.pressed) {
    plotting::Series& cop = fig->AddScatter(first ? "centre of pressure" : "", {m.p_WCop[h_axis] + offset}, {0.0});
    cop.color = "red";
    cop.point_size = 0.9;
  }
  // The ball when it is in this panel (once kicked it leaves the strip).
  if (std::abs(m.p_WBall[h_axis] + offset - panel_centre) > panel_width / 2 - 0.0325) return;
  plotting::Series& ball = fig->AddLine("", {}, {});
  for (const Eigen::Vector2d& q : circle(m.p_WBall, 0.0325)) {
    ball.x.push_back(q.x() + offset);
    ball.y.push_back(q.y());
  }
  ball.x.push_back(ball.x.front());
  ball.y.push_back(ball.y.front());
  ball.color = "#ff7f00";
  ball.line_width = 2;
}

void WriteTraceFigures(const robot_model::RobotModel& model, const TraceData& d, const std::string& dir) {
  for (int axis = 0; axis < 2; ++axis) {
    plotting::Figure f;
    f.title = std::string("ZMP ") + (axis == 0 ? "x" : "y") + " in the support-sole frame";
    f.x_label = "time [s]";
    f.y_label = std::string(axis == 0 ? "x" : "y") + " [mm]";
    f.x_column = "t_s";
    f.y_column = axis == 0 ? "zmp_x_mm" : "zmp_y_mm";
    f.AddLine("reference", d.t, axis == 0 ? d.ref_x : d.ref_y).dashed = true;
    f.AddLine("estimate (motor model + IMU)", d.t, axis == 0 ? d.est_x : d.est_y);
    f.AddLine("centre of pressure (Bullet)", d.t, axis == 0 ? d.cop_x : d.cop_y);
    plotting::WriteFigure(f, std::filesystem::path(dir) / (axis == 0 ? "zmp_x" : "zmp_y"));
  }
  // The key-frame strip: one panel per phase in time order, each centred on the robot's
  // support (the mean of its sole origins), 0.45 m apart, one scale for all.
  const char* colors[] = {"#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#17becf", "#7f7f7f"};
  const std::vector<const TraceData::Moment*> frames = d.KeyFrames();
  constexpr double kPanel = 0.45;  // m
  for (int view = 0; view < 2; ++view) {
    plotting::Figure f;
    f.title = view == 0 ? "side view (x-z): one panel per phase in time order, panels 0.45 m apart, to scale"
                        : "front view (y-z): one panel per phase in time order, panels 0.45 m apart, to scale";
    f.x_label = view == 0 ? "x [m] from the panel's support (panel i at 0.45 i m)" : "y [m] from the panel's support (panel i at 0.45 i m)";
    f.y_label = "z [m]";
    f.equal_aspect = true;
    f.width_px = 1800;
    f.height_px = 620;
    f.legend = "below";
    f.y_range = std::array<double, 2>{-0.02, 0.62};
    f.x_range = std::array<double, 2>{-kPanel / 2, kPanel * (std::max<size_t>(frames.size(), 1) - 0.5)};
    for (size_t i = 0; i < frames.size(); ++i) {
      const TraceData::Moment& m = *frames[i];
      const double centre = 0.5 * (robot_model::FramePose(model, m.X_WLink, model.FrameIndex("LSole")).translation()[view] +
                                   robot_model::FramePose(model, m.X_WLink, model.FrameIndex("RSole")).translation()[view]);
      AddKeyFrame(model, m, view, kPanel * static_cast<double>(i) - centre, kPanel * static_cast<double>(i), kPanel,
                  colors[i % 7], i == 0, &f);
    }
    plotting::WriteFigure(f, std::filesystem::path(dir) / (view == 0 ? "robot_side" : "robot_front"));
  }
}

}  // namespace

ViewInfo TrialViewInfo(const std::string& title, const harness::TrialOutcome& o) {
  ViewInfo info;
  info.title = title;
  info.facts = {{"status", harness::TrialStatusName(o.status)},
                {"distance", Format("%.3f m", o.distance_m)},
                {"angle", Format("%.2f deg", o.angle_rad * 180 / M_PI)},
                {"ball rest", Format("(%.3f, ", o.p_WBallRest.x()) + Format("%.3f) m", o.p_WBallRest.y())},
                {"first contact", o.contact_time_s < 0 ? std::string("none") : Format("%.2f s", o.contact_time_s)},
                {"seed", std::to_string(o.seed)}};
  return info;
}

harness::TrialOutcome WriteKickTrace(const robot_model::RobotModel& model, const KickSetup& setup,
                                     const KickCondition& c, const harness::TrialSpec& spec,
                                     const std::string& dir, const std::string& title) {
  TraceData trace_data;
  stats::CsvWriter csv;
  const harness::TrialObserver observer = [&](const harness::SimWorld& world, const kickstack::Controller& ctrl,
                                              const harness::SensorReading& reading,
                                              const Eigen::VectorXd& command) {
    // The kick engine's trace, or the .kmc kick's (the same fields, docs/kmc.md).
    const auto* kmc = dynamic_cast<const kickstack::KmcKick*>(&ctrl);
    const kickstack::KickEngineTrace& t =
        kmc ? kmc->trace() : dynamic_cast<const kickstack::KickEngine&>(ctrl).trace();
    // The kick sole as simulated (Bullet), in the current support-sole frame S.
    const auto X_WLink = world.LinkPosesFromBullet();
    const bool left_kick = c.leg == robot_model::Side::kLeft;
    const Eigen::Vector3d p_SKickMeas =
        (robot_model::FramePose(model, X_WLink, model.FrameIndex(left_kick ? "RSole" : "LSole")).inverse() *
         robot_model::FramePose(model, X_WLink, model.FrameIndex(left_kick ? "LSole" : "RSole")))
            .translation();
    const harness::ContactSummary& contacts = world.last_cycle_contacts();
    const Eigen::Vector3d& p_WBall = world.ball_state().p_WBall;
    const auto put = [&](const char* name, double value) { csv.Number(name, value, "%.6g"); };
    const auto put_xyz = [&](const std::string& stem, const auto& v, int n) {
      for (int i = 0; i < n; ++i) put((stem + "_" + "xyz"[i] + "_m").c_str(), v[i]);
    };
    csv.Number("t_s", reading.time, "%.3f");
    csv.Text("phase", ctrl.Phase());
    put_xyz("zmp_ref", t.zmp_reference, 2);
    put_xyz("zmp_est", t.zmp_estimate, 2);
    put_xyz("com_target", t.com_target, 3);
    put_xyz("com_est", t.com_estimate, 3);
    put_xyz("kick_foot", t.kick_foot, 3);
    put_xyz("kick_foot_meas", p_SKickMeas, 3);
    put_xyz("cop", contacts.p_WCop, 2);
    put("floor_force_N", contacts.floor_normal_force);
    put("torso_tilt_deg", world.TorsoTilt() * 180 / M_PI);
    put_xyz("ball", p_WBall, 3);
    // The robot's true state (Bullet): the torso pose and the joint angles, from which the
    // view (engine/view.h) poses every link with the model's kinematics.
    const harness::RobotState state = world.robot_state();
    put_xyz("torso", state.X_WT.translation(), 3);
    const Eigen::Quaterniond q_WT(state.X_WT.rotation());
    put("torso_qw", q_WT.w());
    put("torso_qx", q_WT.x());
    put("torso_qy", q_WT.y());
    put("torso_qz", q_WT.z());
    put("torso_roll_cmd_deg", t.torso_command.roll_rad * 180 / M_PI);
    put("torso_pitch_cmd_deg", t.torso_command.pitch_rad * 180 / M_PI);
    put("torso_roll_imu_deg", reading.torso_roll * 180 / M_PI);
    put("torso_pitch_imu_deg", reading.torso_pitch * 180 / M_PI);
    for (int j = 0; j < command.size(); ++j) put(("cmd_" + model.joints()[j].name + "_rad").c_str(), command[j]);
    for (int j = 0; j < reading.joint_angles.size(); ++j) {
      put(("meas_" + model.joints()[j].name + "_rad").c_str(), reading.joint_angles[j]);
    }
    for (int j = 0; j < state.q.size(); ++j) put(("q_" + model.joints()[j].name + "_rad").c_str(), state.q[j]);
    csv.EndRow();
    trace_data.Record(model, world, ctrl.Phase(), t, reading.time);
  };
  const harness::TrialOutcome outcome = harness::RunTrial(model, spec, setup.Factory(c), observer);
  WriteFileAtomically(dir + "/trace.csv", csv.str());
  WriteTraceFigures(model, trace_data, dir);
  const std::string name = title.empty() ? c.name + ", trial " + std::to_string(spec.index) : title;
  WriteFileAtomically(dir + "/view.html", TraceViewHtml(model, csv.str(), dir + "/trace.csv", TrialViewInfo(name, outcome)));
  return outcome;
}


}  // namespace kickbench::engine
