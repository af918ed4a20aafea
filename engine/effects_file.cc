#include "engine/effects_file.h"

#include <set>
#include <stdexcept>

#include "engine/files.h"
#include "robot_model/pt2_motor_model.h"
#include "robot_model/toml_reader.h"
#include "text/echo.h"

namespace kickbench::engine {
namespace {

using robot_model::TomlTableReader;

// A list of strings under `key` (an array of strings, may be empty).
std::vector<std::string> Strings(const TomlTableReader& t, const std::string& key, const std::string& expected) {
  const toml::array* a = t.Node(key).as_array();
  if (a == nullptr) t.Fail(key, expected);
  std::vector<std::string> out;
  for (const toml::node& n : *a) {
    const auto* s = n.as_string();
    if (s == nullptr) t.Fail(key, expected);
    out.push_back(s->get());
  }
  return out;
}

harness::EffectSetting ParseOne(const harness::EffectInfo& info, const TomlTableReader& t) {
  std::set<std::string> keys;
  for (const harness::EffectParamInfo& p : info.params) keys.insert(p.name);
  if (info.target == harness::EffectTarget::kJoints) keys.insert({"joints", "legs"});
  t.RejectUnknown(keys);
  harness::EffectSetting s;
  s.name = info.name;
  for (const harness::EffectParamInfo& p : info.params) {
    if (!t.Has(p.name)) {
      s.values.push_back(p.off);
    } else if (p.integer) {
      s.values.push_back(static_cast<double>(t.Integer(p.name, static_cast<int64_t>(p.min), static_cast<int64_t>(p.max))));
    } else {
      s.values.push_back(t.NumberInRange(p.name, p.min, p.max));
    }
  }
  if (info.target == harness::EffectTarget::kJoints) {
    if (t.Has("joints") && t.Has("legs")) t.Fail("legs", "either 'joints' or 'legs', not both", "both");
    if (t.Has("joints")) {
      s.joints = Strings(t, "joints", "an array of joint names");
      if (s.joints.empty()) t.Fail("joints", "at least one joint name (leave the key out for every joint)", "[]");
    }
    if (t.Has("legs")) {
      const std::vector<std::string> legs = Strings(t, "legs", "an array of \"left\" and \"right\"");
      if (legs.empty()) t.Fail("legs", "\"left\", \"right\" or both", "[]");
      for (const std::string& leg : legs) {
        if (leg != "left" && leg != "right") t.Fail("legs", "\"left\", \"right\" or both", text::Quote(leg));
        const size_t first = leg == "left" ? 0 : robot_model::kNumLegJoints / 2;
        for (size_t i = first; i < first + robot_model::kNumLegJoints / 2; ++i) {
          s.joints.emplace_back(robot_model::kLegJointNames[i]);
        }
      }
    }
  }
  return s;
}

}  // namespace

harness::EffectList ParseEffectsToml(const std::string& text, const std::string& source) {
  const toml::table root = robot_model::ParseTomlText(text, source);
  const TomlTableReader top(source, root);
  top.RejectUnknown({"effects"});
  harness::EffectList out;
  if (!top.Has("effects")) return out;  // an empty overlay: the model as it is
  const TomlTableReader effects = top.Table("effects");
  for (const auto& [key, node] : effects.table()) {
    const std::string name(key.str());
    const harness::EffectInfo* info = harness::FindEffect(name);
    if (info == nullptr) {
      std::string known;
      for (const harness::EffectInfo& e : harness::EffectLibrary()) known += (known.empty() ? "" : ", ") + e.name;
      effects.Fail(name, "an effect of the library (" + known + ")", text::Quote(name));
    }
    if (node.is_array()) {
      for (const TomlTableReader& t : effects.Tables(name)) out.push_back(ParseOne(*info, t));
      if (info->target != harness::EffectTarget::kJoints && effects.Tables(name).size() > 1) {
        effects.Fail(name, "one table (the effect acts on the whole " + std::string(harness::EffectTargetName(info->target)) + ")",
                     "an array of tables");
      }
    } else if (node.is_table()) {
      out.push_back(ParseOne(*info, effects.Table(name)));
    } else {
      effects.Fail(name, "a table of the effect's parameters");
    }
  }
  return out;
}

harness::EffectList LoadEffectsFile(const std::string& path) {
  return ParseEffectsToml(ReadFileOrThrow(path, "effects file"), path);
}

nlohmann::json EffectsJson(const harness::EffectList& effects) {
  nlohmann::json out = nlohmann::json::array();
  for (const harness::EffectSetting& s : effects) {
    const harness::EffectInfo* info = harness::FindEffect(s.name);
    nlohmann::json e = {{"effect", s.name}};
    for (size_t i = 0; info != nullptr && i < info->params.size() && i < s.values.size(); ++i) {
      e[info->params[i].name] = s.values[i];
    }
    if (info != nullptr && info->target == harness::EffectTarget::kJoints) {
      e["joints"] = s.joints.empty() ? nlohmann::json("all") : nlohmann::json(s.joints);
    }
    out.push_back(e);
  }
  return out;
}

nlohmann::json EffectLibraryJson() {
  nlohmann::json out = nlohmann::json::array();
  for (const harness::EffectInfo& e : harness::EffectLibrary()) {
    nlohmann::json params = nlohmann::json::array();
    for (const harness::EffectParamInfo& p : e.params) {
      params.push_back({{"name", p.name}, {"unit", p.unit}, {"off", p.off}, {"min", p.min}, {"max", p.max},
                        {"prior", {p.prior_low, p.prior_high}}, {"integer", p.integer}});
    }
    out.push_back({{"name", e.name}, {"acts_on", harness::EffectTargetName(e.target)}, {"physics", e.physics},
                   {"prior_source", e.source}, {"params", params}});
  }
  return out;
}

std::string EffectLibraryText() {
  std::string out;
  const char* group = "";
  for (const harness::EffectInfo& e : harness::EffectLibrary()) {
    const char* g = harness::EffectTargetName(e.target);
    if (std::string(g) != group) {
      group = g;
      out += std::string(out.empty() ? "" : "\n") + "acting on the " + g +
             (e.target == harness::EffectTarget::kJoints ? " (keys joints = [...] or legs = [...]; neither: every joint)" : "") + ":\n";
    }
    out += "  " + e.name + ": " + e.physics + "\n";
    for (const harness::EffectParamInfo& p : e.params) {
      out += StringPrintf("      %-22s %-10s off %-8g range [%g, %g]  prior [%g, %g]\n", p.name.c_str(), p.unit.c_str(),
                          p.off, p.min, p.max, p.prior_low, p.prior_high);
    }
    out += "      prior from: " + e.source + "\n";
  }
  return out;
}

}  // namespace kickbench::engine
