#include "harness/actuator.h"

#include <algorithm>
#include <stdexcept>

namespace kickbench::harness {

std::vector<ServoParams> MakeServoParams(const robot_model::RobotModel& model,
                                         const std::vector<JointVariation>& variation) {
  if (!variation.empty() && static_cast<int>(variation.size()) != model.num_joints()) {
    throw std::invalid_argument("actuator variation: expected one entry per joint");
  }
  std::vector<ServoParams> params(model.num_joints());
  for (int j = 0; j < model.num_joints(); ++j) {
    const robot_model::ActuatorParams& a = model.joints()[j].actuator;
    const JointVariation v = variation.empty() ? JointVariation{} : variation[j];
    params[j].position_gain = a.position_gain * v.gain_scale;
    params[j].velocity_time_constant = a.velocity_time_constant;
    params[j].torque_limit = a.torque_limit * v.torque_scale;
    params[j].velocity_limit = a.velocity_limit * v.velocity_scale;
  }
  return params;
}

CommandDelayLine::CommandDelayLine(const std::vector<int>& delay_cycles,
                                   const Eigen::VectorXd& initial)
    : delay_(delay_cycles) {
  int longest = 1;
  for (int d : delay_) {
    if (d < 1) throw std::invalid_argument("delay line: every delay must be >= 1 cycle");
    longest = std::max(longest, d);
  }
  history_.assign(longest, initial);
  active_ = initial;
}

const Eigen::VectorXd& CommandDelayLine::Push(const Eigen::VectorXd& command) {
  const int n = static_cast<int>(history_.size());
  head_ = (head_ + 1) % n;
  history_[head_] = command;
  for (int j = 0; j < static_cast<int>(delay_.size()); ++j) {
    // The command pushed (delay - 1) cycles ago acts now.
    active_[j] = history_[(head_ - (delay_[j] - 1) + n) % n][j];
  }
  return active_;
}

void CommandDelayLine::Fill(const Eigen::VectorXd& q) {
  for (auto& h : history_) h = q;
  active_ = q;
}

std::vector<double> CommandDelayLine::InFlight(int joint) const {
  const int n = static_cast<int>(history_.size());
  std::vector<double> out;
  for (int age = delay_[joint] - 2; age >= 0; --age) out.push_back(history_[(head_ - age + n) % n][joint]);
  return out;
}

}  // namespace kickbench::harness
