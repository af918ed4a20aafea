#include "kickstack/preview_controller.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Dense>

namespace kickbench::kickstack {
namespace {

void Require(bool ok, const std::string& field, const std::string& expected, double got) {
  if (!ok) {
    throw std::invalid_argument("preview controller parameter " + field + ": expected " +
                                expected + ", got " + std::to_string(got));
  }
}

void CheckPreviewSize(const char* who, std::size_t got, int expected) {
  if (got != static_cast<std::size_t>(expected)) {
    throw std::invalid_argument(std::string(who) + ": expected a preview of " +
                                std::to_string(expected) + " future ZMP references, got " +
                                std::to_string(got));
  }
}

}  // namespace

PreviewControllerParams PreviewControllerParams::RealRobot() {
  PreviewControllerParams params;
  params.r = kPreviewRRealRobot;
  return params;
}

PreviewControllerParams PreviewControllerParams::SimulatedRobot() {
  PreviewControllerParams params;
  params.r = kPreviewRSimulatedRobot;
  return params;
}

void PreviewControllerParams::Validate() const {
  Require(dt_s > 0.0 && std::isfinite(dt_s), "dt_s", "> 0", dt_s);
  Require(com_height_m > 0.0 && std::isfinite(com_height_m), "com_height_m", "> 0",
          com_height_m);
  Require(gravity_mps2 > 0.0 && std::isfinite(gravity_mps2), "gravity_mps2", "> 0",
          gravity_mps2);
  Require(num_previews >= 1, "num_previews", ">= 1", num_previews);
  Require(qe >= 0.0 && std::isfinite(qe), "qe", ">= 0", qe);
  Require(qx >= 0.0 && std::isfinite(qx), "qx", ">= 0", qx);
  Require(qe + qx > 0.0, "qe + qx", "> 0", qe + qx);
  Require(r > 0.0 && std::isfinite(r), "r", "> 0", r);
  for (int i = 0; i < 3; ++i) {
    Require(observer_ql_diag(i) >= 0.0, "observer_ql_diag[" + std::to_string(i) + "]", ">= 0",
            observer_ql_diag(i));
  }
  for (int i = 0; i < 2; ++i) {
    Require(observer_r0_diag(i) > 0.0, "observer_r0_diag[" + std::to_string(i) + "]", "> 0",
            observer_r0_diag(i));
  }
}

CartTableSystem MakeCartTableSystem(const PreviewControllerParams& params) {
  params.Validate();
  const double dt = params.dt_s;
  const double w = params.gravity_mps2 / params.com_height_m;
  CartTableSystem s;
  s.a0 << 1.0, dt, 0.0,
          w * dt, 1.0, -w * dt,
          0.0, 0.0, 1.0;
  s.b0 << 0.0, 0.0, dt;
  s.c0 << 0.0, 0.0, 1.0;
  s.cm << 1.0, 0.0, 0.0,
          0.0, 0.0, 1.0;
  s.f.row(0) = s.c0 * s.a0;
  s.f.bottomRows(3) = s.a0;
  s.i << 1.0, 0.0, 0.0, 0.0;
  s.a.col(0) = s.i;
  s.a.rightCols(3) = s.f;
  s.b << s.c0 * s.b0, s.b0;
  s.q.setZero();
  s.q(0, 0) = params.qe;
  s.q.bottomRightCorner(3, 3) = s.c0.transpose() * params.qx * s.c0;
  return s;
}

PreviewGains PreviewGainsFromRiccati(const PreviewControllerParams& params,
                                     const Eigen::Matrix4d& p,
                                     const Eigen::Matrix3d& observer_p) {
  PreviewGains g;
  g.params = params;
  g.system = MakeCartTableSystem(params);
  const CartTableSystem& s = g.system;
  g.p = p;
  const double m = params.r + s.b.dot(p * s.b);
  const Eigen::RowVector4d btp = s.b.transpose() * p;
  g.gx = btp * s.f / m;
  g.gi = btp.dot(s.i) / m;
  const Eigen::Matrix4d ac = s.a - s.b * (btp * s.a) / m;
  Eigen::Vector4d x = -ac.transpose() * p * s.i;
  g.gd.resize(params.num_previews);
  g.gd(0) = -g.gi;
  for (int j = 1; j < params.num_previews; ++j) {
    g.gd(j) = s.b.dot(x) / m;
    x = ac.transpose() * x;
  }

  g.observer_p = observer_p;
  const Eigen::Matrix2d r0 = params.observer_r0_diag.asDiagonal();
  const Eigen::Matrix2d innovation_cov = r0 + s.cm * observer_p * s.cm.transpose();
  // L' = (R0 + Cm Po Cm')^-1 Cm Po A0'  (the release's PG), L = A0 Po Cm' (...)^-1.
  const Eigen::Matrix<double, 2, 3> lt =
      innovation_cov.ldlt().solve(s.cm * observer_p * s.a0.transpose());
  g.l = lt.transpose();
  if (!g.gx.allFinite() || !g.gd.allFinite() || !std::isfinite(g.gi) || !g.l.allFinite()) {
    throw std::runtime_error("PreviewGainsFromRiccati: non-finite gains");
  }
  return g;
}

PreviewGains ComputePreviewGains(const PreviewControllerParams& params) {
  const CartTableSystem s = MakeCartTableSystem(params);
  const Eigen::Matrix<double, 1, 1> r(params.r);
  DareSolution controller = SolveDareByIteration(s.a, s.b, s.q, r, Eigen::Matrix4d::Identity(),
                                                 params.controller_dare);
  // The observer is the dual problem: (A0', Cm', Ql, R0), started at Ql as released.
  const Eigen::Matrix3d ql = params.observer_ql_diag.asDiagonal();
  const Eigen::Matrix2d r0 = params.observer_r0_diag.asDiagonal();
  DareSolution observer = SolveDareByIteration(s.a0.transpose(), s.cm.transpose(), ql, r0, ql,
                                               params.observer_dare);
  PreviewGains g = PreviewGainsFromRiccati(params, controller.p, observer.p);
  g.controller_dare = std::move(controller);
  g.observer_dare = std::move(observer);
  return g;
}

PreviewController::PreviewController(std::shared_ptr<const PreviewGains> gains)
    : gains_(std::move(gains)) {
  if (!gains_) throw std::invalid_argument("PreviewController: null gains");
}

void PreviewController::Reset(const Eigen::Vector3d& x) {
  x_ = x;
  error_integral_ = 0.0;
}

void PreviewController::Reset(double com_m, double com_velocity_mps, double zmp_m) {
  Reset(Eigen::Vector3d(com_m, com_velocity_mps, zmp_m));
}

void PreviewController::ResetBumpless(const Eigen::Vector3d& x,
                                      std::span<const double> zmp_preview_m) {
  const PreviewGains& g = *gains_;
  CheckPreviewSize("PreviewController::ResetBumpless", zmp_preview_m.size(),
                   static_cast<int>(g.gd.size()));
  const Eigen::Map<const Eigen::VectorXd> p_ref(zmp_preview_m.data(),
                                                static_cast<Eigen::Index>(zmp_preview_m.size()));
  x_ = x;
  error_integral_ = -(g.gx.dot(x_) + g.gd.dot(p_ref)) / g.gi;
}

CartTableTarget PreviewController::Step(double measured_com_m, double measured_zmp_m,
                                        std::span<const double> zmp_preview_m) {
  const Eigen::Vector2d innovation(measured_com_m - x_(0), measured_zmp_m - x_(2));
  return Advance(innovation, zmp_preview_m);
}

CartTableTarget PreviewController::StepWithoutFeedback(std::span<const double> zmp_preview_m) {
  return Advance(Eigen::Vector2d::Zero(), zmp_preview_m);
}

CartTableTarget PreviewController::Advance(const Eigen::Vector2d& innovation,
                                           std::span<const double> preview) {
  const PreviewGains& g = *gains_;
  CheckPreviewSize("PreviewController::Step", preview.size(), static_cast<int>(g.gd.size()));
  const Eigen::Map<const Eigen::VectorXd> p_ref(preview.data(),
                                                static_cast<Eigen::Index>(preview.size()));
  const double u = -g.gi * error_integral_ - g.gx.dot(x_) - g.gd.dot(p_ref);
  x_ = g.system.a0 * x_ + g.l * innovation + g.system.b0 * u;
  error_integral_ += x_(2) - preview[0];
  return CartTableTarget{x_(0), x_(1), x_(2), u};
}

PreviewController2d::PreviewController2d(std::shared_ptr<const PreviewGains> gains)
    : PreviewController2d(gains, gains) {}

PreviewController2d::PreviewController2d(std::shared_ptr<const PreviewGains> gains_x,
                                         std::shared_ptr<const PreviewGains> gains_y)
    : x_(std::move(gains_x)), y_(std::move(gains_y)) {
  if (x_.num_previews() != y_.num_previews()) {
    throw std::invalid_argument("PreviewController2d: the axes' preview lengths differ (" +
                                std::to_string(x_.num_previews()) + " vs " +
                                std::to_string(y_.num_previews()) + ")");
  }
  preview_x_.resize(x_.num_previews());
  preview_y_.resize(y_.num_previews());
}

void PreviewController2d::Reset(const Eigen::Vector2d& com_m,
                                const Eigen::Vector2d& com_velocity_mps,
                                const Eigen::Vector2d& zmp_m) {
  x_.Reset(com_m.x(), com_velocity_mps.x(), zmp_m.x());
  y_.Reset(com_m.y(), com_velocity_mps.y(), zmp_m.y());
}

void PreviewController2d::ResetBumpless(const Eigen::Vector2d& com_m,
                                        const Eigen::Vector2d& com_velocity_mps,
                                        const Eigen::Vector2d& zmp_m,
                                        std::span<const Eigen::Vector2d> zmp_preview_m) {
  SplitPreview(zmp_preview_m);
  x_.ResetBumpless(Eigen::Vector3d(com_m.x(), com_velocity_mps.x(), zmp_m.x()), preview_x_);
  y_.ResetBumpless(Eigen::Vector3d(com_m.y(), com_velocity_mps.y(), zmp_m.y()), preview_y_);
}

void PreviewController2d::SplitPreview(std::span<const Eigen::Vector2d> preview) {
  CheckPreviewSize("PreviewController2d", preview.size(), x_.num_previews());
  for (std::size_t j = 0; j < preview.size(); ++j) {
    preview_x_[j] = preview[j].x();
    preview_y_[j] = preview[j].y();
  }
}

namespace {
CartTableTarget2d Combine(const CartTableTarget& tx, const CartTableTarget& ty) {
  CartTableTarget2d t;
  t.com_m = {tx.com_m, ty.com_m};
  t.com_velocity_mps = {tx.com_velocity_mps, ty.com_velocity_mps};
  t.zmp_m = {tx.zmp_m, ty.zmp_m};
  t.zmp_rate_mps = {tx.zmp_rate_mps, ty.zmp_rate_mps};
  return t;
}
}  // namespace

CartTableTarget2d PreviewController2d::Step(const Eigen::Vector2d& measured_com_m,
                                            const Eigen::Vector2d& measured_zmp_m,
                                            std::span<const Eigen::Vector2d> zmp_preview_m) {
  SplitPreview(zmp_preview_m);
  const CartTableTarget tx = x_.Step(measured_com_m.x(), measured_zmp_m.x(), preview_x_);
  const CartTableTarget ty = y_.Step(measured_com_m.y(), measured_zmp_m.y(), preview_y_);
  return Combine(tx, ty);
}

CartTableTarget2d PreviewController2d::StepWithoutFeedback(
    std::span<const Eigen::Vector2d> zmp_preview_m) {
  SplitPreview(zmp_preview_m);
  return Combine(x_.StepWithoutFeedback(preview_x_), y_.StepWithoutFeedback(preview_y_));
}

}  // namespace kickbench::kickstack
