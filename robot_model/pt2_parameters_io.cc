// PT2 parameter tables in TOML. See pt2_parameters_io.h.
#include "robot_model/pt2_parameters_io.h"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <toml++/toml.h>

namespace kickbench::robot_model {
namespace {

std::string Where(const std::string& source, const toml::node& node) {
  const auto line = node.source().begin.line;
  return line > 0 ? source + ":" + std::to_string(line) : source;
}

std::string TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

double PositiveNumber(const toml::node& node, const std::string& key, const std::string& source) {
  if (!node.is_floating_point() && !node.is_integer()) {
    throw std::invalid_argument(Where(source, node) + ": key '" + key +
                                "': expected a number > 0, got " + TypeName(node));
  }
  const double value = node.value<double>().value();
  if (!std::isfinite(value) || !(value > 0.0)) {
    std::ostringstream s;
    s << value;
    throw std::invalid_argument(Where(source, node) + ": key '" + key +
                                "': expected a number > 0, got " + s.str());
  }
  return value;
}

std::string TomlNumber(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  std::string s(buffer.data(), result.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a TOML float
  return s;
}

}  // namespace

Pt2ParameterSet ParsePt2Toml(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto line = e.source().begin.line;
    throw std::invalid_argument(source + ":" + std::to_string(line) + ": invalid TOML: " +
                                std::string(e.description()));
  }
  const toml::node* pt2_node = root.get("pt2");
  if (pt2_node == nullptr) {
    throw std::invalid_argument(source + ": expected a [pt2] table with one [pt2.<joint>] "
                                "table per joint, got none");
  }
  const toml::table* pt2 = pt2_node->as_table();
  if (pt2 == nullptr) {
    throw std::invalid_argument(Where(source, *pt2_node) + ": key 'pt2': expected a table, got " +
                                TypeName(*pt2_node));
  }
  Pt2ParameterSet set;
  for (auto&& [key, node] : *pt2) {
    const std::string name(key.str());
    const std::string full = "pt2." + name;
    if (name == "period_s") {
      set.discretisation.period_s = PositiveNumber(node, full, source);
    } else if (name == "substeps") {
      const auto value = node.value<int64_t>();
      if (!node.is_integer() || *value < 1 || *value > 10000) {
        throw std::invalid_argument(Where(source, node) + ": key '" + full +
                                    "': expected an integer in [1, 10000], got " +
                                    (node.is_integer() ? std::to_string(*value) : TypeName(node)));
      }
      set.discretisation.substeps = static_cast<int>(*value);
    } else if (name == "velocity_limit") {
      if (!node.is_string()) {
        throw std::invalid_argument(Where(source, node) + ": key '" + full +
                                    "': expected \"symmetric\" or \"positive_only\", got " +
                                    TypeName(node));
      }
      set.discretisation.velocity_limit =
          ParseVelocityLimit(*node.value<std::string>(), Where(source, node) + ": key '" + full + "'");
    } else if (const toml::table* joint = node.as_table()) {
      Pt2Parameters p;
      std::array<bool, 4> seen{};
      for (auto&& [jkey, jnode] : *joint) {
        const std::string k(jkey.str());
        const std::string jfull = full + "." + k;
        if (k == "time_constant_s") {
          p.time_constant_s = PositiveNumber(jnode, jfull, source);
          seen[0] = true;
        } else if (k == "damping") {
          p.damping = PositiveNumber(jnode, jfull, source);
          seen[1] = true;
        } else if (k == "max_velocity_rad_s") {
          p.max_velocity_rad_s = PositiveNumber(jnode, jfull, source);
          seen[2] = true;
        } else if (k == "gain") {
          p.gain = PositiveNumber(jnode, jfull, source);
          seen[3] = true;
        } else {
          throw std::invalid_argument(
              Where(source, jnode) + ": unknown key '" + jfull +
              "' (expected time_constant_s, damping, max_velocity_rad_s, gain)");
        }
      }
      constexpr std::array<const char*, 4> kKeys = {"time_constant_s", "damping",
                                                    "max_velocity_rad_s", "gain"};
      for (int i = 0; i < 4; ++i) {
        if (!seen[i]) {
          throw std::invalid_argument(Where(source, node) + ": table '" + full +
                                      "' is missing key '" + kKeys[i] + "'");
        }
      }
      set.joints[name] = p;
    } else {
      throw std::invalid_argument(
          Where(source, node) + ": unknown key '" + full +
          "' (expected period_s, substeps, velocity_limit or a [pt2.<joint>] table)");
    }
  }
  if (set.joints.empty()) {
    throw std::invalid_argument(Where(source, *pt2_node) +
                                ": table 'pt2': expected at least one [pt2.<joint>] table, got none");
  }
  return set;
}

Pt2ParameterSet ReadPt2Toml(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::invalid_argument(path + ": expected a readable TOML file, could not open it");
  }
  std::ostringstream contents;
  contents << in.rdbuf();
  return ParsePt2Toml(contents.str(), path);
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
