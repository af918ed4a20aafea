#include "engine/view.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "engine/files.h"
#include "engine/report_html.h"
#include "robot_model/kinematics.h"
#include "stats/csv_table.h"

namespace kickbench::engine {
namespace {

// Rounded for the page: `digits` decimals (the page draws and plots; 0.1 mm and 0.01 deg are
// below what it can show).
double Round(double v, double scale) { return std::round(v * scale) / scale; }

// Pose as 7 integers: position in 0.1 mm, unit quaternion (w, x, y, z) times 10^4.
void AppendPose(const Eigen::Isometry3d& X, nlohmann::json* out) {
  const Eigen::Quaterniond q(X.rotation());
  for (int i = 0; i < 3; ++i) out->push_back(static_cast<long>(std::lround(X.translation()[i] * 1e4)));
  for (double c : {q.w(), q.x(), q.y(), q.z()}) out->push_back(static_cast<long>(std::lround(c * 1e4)));
}

nlohmann::json PoseJson(const Eigen::Isometry3d& X) {
  nlohmann::json a = nlohmann::json::array();
  const Eigen::Quaterniond q(X.rotation());
  for (int i = 0; i < 3; ++i) a.push_back(Round(X.translation()[i], 1e6));
  for (double c : {q.w(), q.x(), q.y(), q.z()}) a.push_back(Round(c, 1e6));
  return a;
}

const char* ShapeType(robot_model::CollisionShape::Type t) {
  switch (t) {
    case robot_model::CollisionShape::Type::kBox: return "box";
    case robot_model::CollisionShape::Type::kSphere: return "sphere";
    case robot_model::CollisionShape::Type::kCylinder: return "cylinder";
  }
  return "?";
}

// The JSON string safe inside a <script> element.
std::string ScriptSafe(std::string json) {
  std::string out;
  out.reserve(json.size());
  for (size_t i = 0; i < json.size(); ++i) {
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += json[i];
    }
  }
  return out;
}

}  // namespace

std::string TraceViewHtml(const robot_model::RobotModel& model, const std::string& trace_csv,
                          const std::string& source, const ViewInfo& info) {
  const stats::CsvTable table = stats::CsvTable::Parse(trace_csv, source);
  const int n = table.num_rows();
  if (n < 1) throw std::invalid_argument("trace " + source + ": expected at least one cycle, got none");
  const auto col = [&](const std::string& name) { return table.NumericColumn(name); };
  const Eigen::VectorXd t = col("t_s");
  const int phase_col = table.ColumnIndex("phase");
  const Eigen::MatrixXd torso = table.NumericColumns(
      {"torso_x_m", "torso_y_m", "torso_z_m", "torso_qw", "torso_qx", "torso_qy", "torso_qz"});
  const int nj = model.num_joints();
  std::vector<std::string> q_names, cmd_names, meas_names;
  for (const auto& j : model.joints()) {
    q_names.push_back("q_" + j.name + "_rad");
    cmd_names.push_back("cmd_" + j.name + "_rad");
    meas_names.push_back("meas_" + j.name + "_rad");
  }
  const Eigen::MatrixXd q = table.NumericColumns(q_names);
  const Eigen::MatrixXd cmd = table.NumericColumns(cmd_names);
  const Eigen::MatrixXd meas = table.NumericColumns(meas_names);
  const Eigen::MatrixXd ball = table.NumericColumns({"ball_x_m", "ball_y_m", "ball_z_m"});
  const Eigen::MatrixXd zmp = table.NumericColumns({"zmp_ref_x_m", "zmp_ref_y_m", "zmp_est_x_m", "zmp_est_y_m"});
  const Eigen::MatrixXd com = table.NumericColumns({"com_target_x_m", "com_target_y_m", "com_est_x_m", "com_est_y_m"});
  const Eigen::MatrixXd cop = table.NumericColumns({"cop_x_m", "cop_y_m", "floor_force_N"});
  const Eigen::VectorXd kick_foot_y = col("kick_foot_y_m");

  // The links that carry a shape, and their shapes.
  nlohmann::json shapes = nlohmann::json::array();
  std::vector<int> drawn;
  for (int l = 0; l < model.num_links(); ++l) {
    const robot_model::Link& link = model.links()[l];
    if (link.collisions.empty()) continue;
    for (const robot_model::CollisionShape& s : link.collisions) {
      // Only what is there: the foot's two sole boxes overlap (one touches the floor, one the
      // ball); draw the floor's, the toe's cylinders and everything else.
      if (s.type == robot_model::CollisionShape::Type::kBox && s.touches == robot_model::CollisionShape::Touches::kBall) continue;
      nlohmann::json js = {{"link", static_cast<int>(drawn.size())}, {"type", ShapeType(s.type)}, {"X", PoseJson(s.X_LS)}};
      js["size"] = {Round(s.box_size.x(), 1e6), Round(s.box_size.y(), 1e6), Round(s.box_size.z(), 1e6)};
      js["radius"] = Round(s.radius, 1e6);
      js["length"] = Round(s.length, 1e6);
      js["sole"] = s.type == robot_model::CollisionShape::Type::kBox && s.touches == robot_model::CollisionShape::Touches::kFloor;
      js["side"] = link.name.empty() ? "" : link.name.substr(0, 1);
      shapes.push_back(js);
    }
    drawn.push_back(l);
  }
  nlohmann::json link_names = nlohmann::json::array();
  for (int l : drawn) link_names.push_back(model.links()[l].name);

  // S: the support sole at the first cycle after the start (trace figures' convention).
  const int lsole = model.FrameIndex("LSole"), rsole = model.FrameIndex("RSole");
  nlohmann::json poses = nlohmann::json::array();
  nlohmann::json phases = nlohmann::json::array(), phase_of = nlohmann::json::array();
  nlohmann::json ts = nlohmann::json::array(), ball_json = nlohmann::json::array();
  nlohmann::json zmp_w = nlohmann::json::array(), cop_w = nlohmann::json::array();
  nlohmann::json series = nlohmann::json::object();
  for (const char* s : {"zmp_ref_x", "zmp_ref_y", "zmp_est_x", "zmp_est_y", "cop_x", "cop_y", "com_target_x",
                        "com_target_y", "com_est_x", "com_est_y"}) {
    series[s] = nlohmann::json::array();
  }
  nlohmann::json joints_cmd = nlohmann::json::array(), joints_meas = nlohmann::json::array(),
                 joints_q = nlohmann::json::array();
  bool have_s = false;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  std::string support;
  for (int r = 0; r < n; ++r) {
    Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
    Eigen::Quaterniond quat(torso(r, 3), torso(r, 4), torso(r, 5), torso(r, 6));
    if (!(quat.norm() > 0.5)) {
      throw std::invalid_argument("trace " + source + ":" + std::to_string(table.LineOfRow(r)) +
                                  ": torso_q*: expected a unit quaternion, got norm " + std::to_string(quat.norm()));
    }
    X_WT.linear() = quat.normalized().toRotationMatrix();
    X_WT.translation() = torso.row(r).head<3>().transpose();
    const Eigen::VectorXd qr = q.row(r).transpose();
    const std::vector<Eigen::Isometry3d> X_WL = robot_model::ComputeLinkPoses(model, qr, X_WT);
    for (int l : drawn) AppendPose(X_WL[l], &poses);
    const std::string& phase = table.Cell(r, phase_col);
    int pi = -1;
    for (size_t i = 0; i < phases.size(); ++i) {
      if (phases[i] == phase) pi = static_cast<int>(i);
    }
    if (pi < 0) {
      pi = static_cast<int>(phases.size());
      phases.push_back(phase);
    }
    phase_of.push_back(pi);
    ts.push_back(Round(t[r], 1e3));
    for (int i = 0; i < 3; ++i) ball_json.push_back(Round(ball(r, i), 1e5));
    if (!have_s && phase != "settle" && phase != "start") {
      const bool left_kick = kick_foot_y[r] > 0;  // the kick foot left of the support foot
      X_WS = robot_model::FramePose(model, X_WL, left_kick ? rsole : lsole);
      support = left_kick ? "RSole" : "LSole";
      have_s = true;
    }
    const Eigen::Isometry3d X_SW = X_WS.inverse();
    const Eigen::Vector3d cop_s = X_SW * Eigen::Vector3d(cop(r, 0), cop(r, 1), 0);
    const bool pressed = cop(r, 2) > 1.0;  // N: a centre of pressure only with floor contact
    const auto mm = [](double v) { return Round(v * 1e3, 1e2); };
    if (have_s) {
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector3d p = X_WS * Eigen::Vector3d(zmp(r, 2 * k), zmp(r, 2 * k + 1), 0);
        zmp_w.push_back(Round(p.x(), 1e4));
        zmp_w.push_back(Round(p.y(), 1e4));
      }
      series["zmp_ref_x"].push_back(mm(zmp(r, 0)));
      series["zmp_ref_y"].push_back(mm(zmp(r, 1)));
      series["zmp_est_x"].push_back(mm(zmp(r, 2)));
      series["zmp_est_y"].push_back(mm(zmp(r, 3)));
      series["com_target_x"].push_back(mm(com(r, 0)));
      series["com_target_y"].push_back(mm(com(r, 1)));
      series["com_est_x"].push_back(mm(com(r, 2)));
      series["com_est_y"].push_back(mm(com(r, 3)));
      series["cop_x"].push_back(pressed ? nlohmann::json(mm(cop_s.x())) : nlohmann::json(nullptr));
      series["cop_y"].push_back(pressed ? nlohmann::json(mm(cop_s.y())) : nlohmann::json(nullptr));
    } else {
      for (int k = 0; k < 4; ++k) zmp_w.push_back(nullptr);
      for (auto& [name, s] : series.items()) s.push_back(nullptr);
    }
    if (pressed) {
      cop_w.push_back(Round(cop(r, 0), 1e4));
      cop_w.push_back(Round(cop(r, 1), 1e4));
    } else {
      cop_w.push_back(nullptr);
      cop_w.push_back(nullptr);
    }
    for (int j = 0; j < nj; ++j) {
      joints_cmd.push_back(Round(cmd(r, j) * 180 / M_PI, 1e2));
      joints_meas.push_back(Round(meas(r, j) * 180 / M_PI, 1e2));
      joints_q.push_back(Round(q(r, j) * 180 / M_PI, 1e2));
    }
  }
  nlohmann::json joint_names = nlohmann::json::array();
  for (const auto& j : model.joints()) joint_names.push_back(j.name);
  nlohmann::json facts = nlohmann::json::array();
  for (const auto& [k, v] : info.facts) facts.push_back({k, v});
  const nlohmann::json data = {
      {"title", info.title},  {"facts", facts},          {"robot", model.name()},   {"t", ts},
      {"phases", phases},     {"phase", phase_of},       {"links", link_names},     {"shapes", shapes},
      {"poses", poses},       {"ball", ball_json},       {"ball_radius", 0.0325},   {"zmp_w", zmp_w},
      {"cop_w", cop_w},       {"series", series},        {"support", support},      {"joints", joint_names},
      {"cmd_deg", joints_cmd}, {"meas_deg", joints_meas}, {"q_deg", joints_q},
  };
  std::string html = ViewerTemplate();
  const std::string data_marker = "/*KB_DATA*/null", title_marker = "KB_TITLE";
  for (size_t p = html.find(title_marker); p != std::string::npos; p = html.find(title_marker, p)) {
    const std::string escaped = HtmlEscape(info.title);
    html.replace(p, title_marker.size(), escaped);
    p += escaped.size();
  }
  const size_t at = html.find(data_marker);
  if (at == std::string::npos) throw std::logic_error("engine/assets/viewer.html: no data marker");
  html.replace(at, data_marker.size(), ScriptSafe(data.dump()));
  return html;
}

namespace {

// A small RGB raster for the video's frames: convex polygons, discs and lines, no
// anti-aliasing (what a video of a few megabytes needs, nothing more).
struct Raster {
  int w, h;
  std::vector<unsigned char> rgb;
  Raster(int width, int height) : w(width), h(height), rgb(static_cast<size_t>(width) * height * 3) {}
  void Put(int x, int y, const std::array<int, 3>& c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    unsigned char* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
    for (int i = 0; i < 3; ++i) p[i] = static_cast<unsigned char>(std::clamp(c[i], 0, 255));
  }
  // Fills a convex polygon (screen pixels) row by row.
  void FillConvex(const std::vector<Eigen::Vector2d>& poly, const std::array<int, 3>& c) {
    if (poly.size() < 3) return;
    double y0 = 1e18, y1 = -1e18;
    for (const auto& p : poly) y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    for (int y = std::max(0, static_cast<int>(std::ceil(y0 - 0.5))); y <= std::min(h - 1, static_cast<int>(std::floor(y1 - 0.5))); ++y) {
      const double yc = y + 0.5;
      double xl = 1e18, xr = -1e18;
      for (size_t i = 0; i < poly.size(); ++i) {
        const Eigen::Vector2d& a = poly[i];
        const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
        if ((a.y() <= yc && b.y() > yc) || (b.y() <= yc && a.y() > yc)) {
          const double x = a.x() + (yc - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
          xl = std::min(xl, x);
          xr = std::max(xr, x);
        }
      }
      for (int x = std::max(0, static_cast<int>(std::ceil(xl - 0.5))); x <= std::min(w - 1, static_cast<int>(std::floor(xr - 0.5))); ++x) Put(x, y, c);
    }
  }
  void Line(Eigen::Vector2d a, Eigen::Vector2d b, const std::array<int, 3>& c) {
    const int n = static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff())) + 1;
    if (n > 4 * (w + h)) return;
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / n);
      Put(static_cast<int>(p.x()), static_cast<int>(p.y()), c);
    }
  }
};

std::vector<Eigen::Vector2d> Hull2d(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// The view's camera (viewer.html's cameraFor, follow robot): pinhole, 40 deg vertical field.
struct Camera {
  Eigen::Vector3d eye, f, r, u;
  double F, cx, cy;
  Camera(const Eigen::Vector3d& p_WTorso, int w, int h) {
    const double az = -55 * M_PI / 180, el = 18 * M_PI / 180, dist = 1.7;
    const Eigen::Vector3d target(p_WTorso.x() + 0.1, p_WTorso.y(), 0.22);
    eye = target + dist * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    f = (target - eye).normalized();
    r = f.cross(Eigen::Vector3d::UnitZ()).normalized();
    u = r.cross(f);
    F = (h / 2.0) / std::tan(20 * M_PI / 180);
    cx = w / 2.0;
    cy = h / 2.0;
  }
  double Depth(const Eigen::Vector3d& p) const { return (p - eye).dot(f); }
  Eigen::Vector2d Project(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - eye;
    const double z = std::max(d.dot(f), 0.02);
    return {cx + F * d.dot(r) / z, cy - F * d.dot(u) / z};
  }
};

}  // namespace

int WriteTraceVideo(const robot_model::RobotModel& model, const std::string& trace_path,
                    const std::string& video_path, const std::string& option) {
  const stats::CsvTable table = stats::CsvTable::Parse(ReadFileOrThrow(trace_path, "trace"), trace_path);
  const Eigen::MatrixXd torso = table.NumericColumns(
      {"torso_x_m", "torso_y_m", "torso_z_m", "torso_qw", "torso_qx", "torso_qy", "torso_qz"});
  std::vector<std::string> q_names;
  for (const auto& j : model.joints()) q_names.push_back("q_" + j.name + "_rad");
  const Eigen::MatrixXd q = table.NumericColumns(q_names);
  const Eigen::MatrixXd ball = table.NumericColumns({"ball_x_m", "ball_y_m", "ball_z_m"});
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) {
    throw std::invalid_argument(option + ": expected ffmpeg on PATH to write " + video_path +
                                " (Debian package ffmpeg), found none");
  }
  constexpr int kW = 640, kH = 480;
  const std::filesystem::path final_path(video_path);
  const std::filesystem::path partial =
      final_path.parent_path() / ("." + final_path.stem().string() + ".partial" + final_path.extension().string());
  if (!final_path.parent_path().empty()) std::filesystem::create_directories(final_path.parent_path());
  const bool mp4 = final_path.extension() == ".mp4";
  const std::string command = "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s " + std::to_string(kW) + "x" +
                              std::to_string(kH) + " -r 25 -i - " + (mp4 ? "-c:v libx264 -pix_fmt yuv420p " : "") +
                              "'" + partial.string() + "'";
  // A failing ffmpeg closes the pipe: its error is the exit status, not a SIGPIPE.
  struct sigaction ignore {}, previous {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &previous);
  FILE* pipe = ::popen(command.c_str(), "w");
  if (pipe == nullptr) {
    ::sigaction(SIGPIPE, &previous, nullptr);
    throw std::invalid_argument(option + ": could not start ffmpeg for " + video_path);
  }
  int frames = 0;
  for (int r = 0; r < table.num_rows(); r += 2) {
    Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
    X_WT.linear() = Eigen::Quaterniond(torso(r, 3), torso(r, 4), torso(r, 5), torso(r, 6)).normalized().toRotationMatrix();
    X_WT.translation() = torso.row(r).head<3>().transpose();
    const std::vector<Eigen::Isometry3d> X_WL = robot_model::ComputeLinkPoses(model, q.row(r).transpose(), X_WT);
    const Camera cam(X_WT.translation(), kW, kH);
    Raster img(kW, kH);
    // Sky, carpet (the horizon where the floor plane meets infinity), grid.
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) img.Put(x, y, {int(207 + 30.0 * y / kH), int(227 + 18.0 * y / kH), 247});
    }
    const auto floor_quad = [&](double x0, double y0, double x1, double y1) {
      return std::vector<Eigen::Vector3d>{{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
    };
    for (double x = -3; x < 9; x += 0.5) {
      for (double y = -4; y < 4; y += 0.5) {
        std::vector<Eigen::Vector2d> poly;
        bool front = true;
        for (const Eigen::Vector3d& p : floor_quad(x, y, x + 0.5, y + 0.5)) {
          front = front && cam.Depth(p) > 0.05;
          poly.push_back(cam.Project(p));
        }
        if (!front) continue;
        img.FillConvex(poly, {63, 143, 63});
        for (size_t i = 0; i < poly.size(); ++i) img.Line(poly[i], poly[(i + 1) % poly.size()], {150, 195, 150});
      }
    }
    // Support polygon: the sole boxes' lower corners within 4 mm of the floor.
    std::vector<Eigen::Vector2d> support;
    struct Item {
      double depth;
      std::vector<Eigen::Vector2d> poly;
      std::array<int, 3> color;
    };
    std::vector<Item> items;
    for (int l = 0; l < model.num_links(); ++l) {
      const robot_model::Link& link = model.links()[l];
      for (const robot_model::CollisionShape& s : link.collisions) {
        if (s.type == robot_model::CollisionShape::Type::kBox && s.touches == robot_model::CollisionShape::Touches::kBall) continue;
        const Eigen::Isometry3d X = X_WL[l] * s.X_LS;
        std::vector<Eigen::Vector2d> pts;
        if (s.type == robot_model::CollisionShape::Type::kSphere) {
          const Eigen::Vector2d c = cam.Project(X.translation());
          const double rad = cam.F * s.radius / std::max(cam.Depth(X.translation()), 0.05);
          for (int i = 0; i < 24; ++i) pts.push_back(c + rad * Eigen::Vector2d(std::cos(2 * M_PI * i / 24), std::sin(2 * M_PI * i / 24)));
        } else {
          for (const Eigen::Vector3d& e : robot_model::ShapeEdgePoints(s, 16)) {
            const Eigen::Vector3d p = X * e;
            pts.push_back(cam.Project(p));
            if (s.type == robot_model::CollisionShape::Type::kBox && s.touches == robot_model::CollisionShape::Touches::kFloor &&
                p.z() < 0.004) {
              support.push_back(cam.Project(Eigen::Vector3d(p.x(), p.y(), 0)));
            }
          }
        }
        const char side = link.name.empty() ? ' ' : link.name[0];
        const std::array<int, 3> color = side == 'L' ? std::array<int, 3>{182, 188, 202}
                                         : side == 'R' ? std::array<int, 3>{206, 198, 186}
                                                       : std::array<int, 3>{212, 212, 212};
        items.push_back({cam.Depth(X.translation()), Hull2d(pts), color});
      }
    }
    const Eigen::Vector3d p_WBall = ball.row(r).transpose();
    {
      const Eigen::Vector2d c = cam.Project(p_WBall);
      const double rad = cam.F * 0.0325 / std::max(cam.Depth(p_WBall), 0.05);
      std::vector<Eigen::Vector2d> pts;
      for (int i = 0; i < 32; ++i) pts.push_back(c + rad * Eigen::Vector2d(std::cos(2 * M_PI * i / 32), std::sin(2 * M_PI * i / 32)));
      items.push_back({cam.Depth(p_WBall), pts, {255, 120, 0}});
    }
    if (support.size() >= 3) img.FillConvex(Hull2d(support), {230, 205, 40});
    std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.depth > b.depth; });
    for (const Item& it : items) {
      img.FillConvex(it.poly, it.color);
      const std::array<int, 3> edge = {it.color[0] * 6 / 10, it.color[1] * 6 / 10, it.color[2] * 6 / 10};
      for (size_t i = 0; i < it.poly.size(); ++i) img.Line(it.poly[i], it.poly[(i + 1) % it.poly.size()], edge);
    }
    if (std::fwrite(img.rgb.data(), 1, img.rgb.size(), pipe) != img.rgb.size()) break;
    ++frames;
  }
  const int status = ::pclose(pipe);
  ::sigaction(SIGPIPE, &previous, nullptr);
  if (status != 0 || frames == 0) {
    std::filesystem::remove(partial);
    throw std::invalid_argument(option + ": ffmpeg could not write " + video_path + " (exit status " +
                                std::to_string(status) + ")");
  }
  std::filesystem::rename(partial, final_path);
  return frames;
}

void WriteTraceView(const robot_model::RobotModel& model, const std::string& trace_path,
                    const std::string& view_path, const ViewInfo& info) {
  const std::string csv = ReadFileOrThrow(trace_path, "trace");
  WriteFileAtomically(view_path, TraceViewHtml(model, csv, trace_path, info));
}

}  // namespace kickbench::engine
