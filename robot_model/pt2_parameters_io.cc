// PT2 parameter tables in TOML. See pt2_parameters_io.h.
#include "robot_model/pt2_parameters_io.h"

#include <array>
#include <charconv>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <toml++/toml.h>

#include "robot_model/toml_reader.h"
#include "text/input_file.h"

namespace kickbench::robot_model {
namespace {

std::string TomlNumber(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  std::string s(buffer.data(), result.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a TOML float
  return s;
}

}  // namespace

Pt2ParameterSet ParsePt2Toml(const std::string& text, const std::string& source) {
  const toml::table root = ParseTomlText(text, source);
  const TomlTableReader top(source, root);
  if (!top.Has("pt2") || !top.Node("pt2").is_table()) {
    top.Fail("pt2", "a [pt2] table with one [pt2.<joint>] table per joint");
  }
  const TomlTableReader pt2 = top.Table("pt2");
  Pt2ParameterSet set;
  if (pt2.Has("period_s")) set.discretisation.period_s = pt2.PositiveNumber("period_s");
  if (pt2.Has("substeps")) set.discretisation.substeps = static_cast<int>(pt2.Integer("substeps", 1, 10000));
  if (pt2.Has("velocity_limit")) {
    set.discretisation.velocity_limit = ParseVelocityLimit(
        pt2.Choice("velocity_limit", {"symmetric", "positive_only"}), pt2.Dotted("velocity_limit"));
  }
  for (auto&& [key, node] : pt2.table()) {
    const std::string name(key.str());
    if (name == "period_s" || name == "substeps" || name == "velocity_limit") continue;
    if (!node.is_table()) {
      pt2.Fail(name, "a [pt2.<joint>] table or one of period_s, substeps, velocity_limit");
    }
    const TomlTableReader joint = pt2.Table(name);
    Pt2Parameters p;
    p.time_constant_s = joint.PositiveNumber("time_constant_s");
    p.damping = joint.PositiveNumber("damping");
    p.max_velocity_rad_s = joint.PositiveNumber("max_velocity_rad_s");
    p.gain = joint.PositiveNumber("gain");
    joint.RejectUnknown();
    set.joints[name] = p;
  }
  if (set.joints.empty()) top.Fail("pt2", "at least one [pt2.<joint>] table", "none");
  return set;
}

Pt2ParameterSet ReadPt2Toml(const std::string& path) {
  return ParsePt2Toml(text::ReadInputFile(path, path, path + ": expected a readable TOML file, could not open it"), path);
}

LegPt2Parameters ToLegPt2Parameters(const Pt2ParameterSet& set, const std::string& source) {
  LegPt2Parameters legs;
  for (int j = 0; j < kNumLegJoints; ++j) {
    const auto it = set.joints.find(std::string(kLegJointNames[j]));
    if (it == set.joints.end()) {
      throw std::invalid_argument(source + ": expected a table [pt2." +
                                  std::string(kLegJointNames[j]) + "] (all 12 leg joints), got none");
    }
    legs.joints[j] = it->second;
  }
  return legs;
}

Pt2ParameterSet FromLegPt2Parameters(const LegPt2Parameters& legs,
                                     const Pt2Discretisation& discretisation) {
  Pt2ParameterSet set;
  set.discretisation = discretisation;
  for (int j = 0; j < kNumLegJoints; ++j) set.joints[std::string(kLegJointNames[j])] = legs.joints[j];
  return set;
}

void WritePt2Toml(std::ostream& out, const Pt2ParameterSet& set,
                  std::span<const std::string> comment_lines,
                  const std::map<std::string, std::vector<std::string>>& joint_comments) {
  for (const std::string& line : comment_lines) out << "# " << line << "\n";
  out << "[pt2]\n";
  out << "period_s = " << TomlNumber(set.discretisation.period_s) << "\n";
  out << "substeps = " << set.discretisation.substeps << "\n";
  out << "velocity_limit = \"" << VelocityLimitName(set.discretisation.velocity_limit) << "\"\n";
  std::vector<std::string> order;
  for (const std::string_view leg : kLegJointNames) {
    if (set.joints.count(std::string(leg))) order.emplace_back(leg);
  }
  for (const auto& [name, p] : set.joints) {
    if (FindLegJoint(name) < 0) order.push_back(name);
  }
  for (const std::string& name : order) {
    const Pt2Parameters& p = set.joints.at(name);
    out << "\n";
    if (const auto it = joint_comments.find(name); it != joint_comments.end()) {
      for (const std::string& line : it->second) out << "# " << line << "\n";
    }
    out << "[pt2." << name << "]\n";
    out << "time_constant_s = " << TomlNumber(p.time_constant_s) << "\n";
    out << "damping = " << TomlNumber(p.damping) << "\n";
    out << "max_velocity_rad_s = " << TomlNumber(p.max_velocity_rad_s) << "\n";
    out << "gain = " << TomlNumber(p.gain) << "\n";
  }
}

}  // namespace kickbench::robot_model
