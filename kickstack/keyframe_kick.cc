#include "kickstack/keyframe_kick.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <toml++/toml.h>

namespace kickbench::kickstack {
namespace {

[[noreturn]] void Fail(const std::string& message) { throw std::invalid_argument(message); }

std::string Show(const toml::node& node) {
  std::ostringstream os;
  if (node.is_string()) {
    os << "the string \"" << *node.value<std::string>() << "\"";
  } else if (node.is_integer() || node.is_floating_point()) {
    os << *node.value<double>();
  } else if (node.is_boolean()) {
    os << (*node.value<bool>() ? "true" : "false");
  } else if (const toml::array* a = node.as_array()) {
    os << "an array of " << a->size();
    if (a->size() > 0 && !a->is_homogeneous(toml::node_type::floating_point) &&
        !a->is_homogeneous(toml::node_type::integer)) {
      os << " (not all numbers)";
    }
  } else if (node.is_table()) {
    os << "a table";
  } else {
    os << "a " << node.type();
  }
  return os.str();
}

// Reads one TOML table, checking types; Finish() rejects keys nobody asked for. Messages:
// "<file>:<line>:<column>: <dotted key>: expected <what>, got <what arrived>".
class TableReader {
 public:
  TableReader(const std::string& file, const toml::table& table, std::string path)
      : file_(file), table_(table), path_(std::move(path)) {}

  std::string String(const std::string& key, const char* expected = "a non-empty string") {
    const toml::node& node = Get(key, expected);
    if (!node.is_string() || node.value<std::string>()->empty()) Bad(node, key, expected);
    return *node.value<std::string>();
  }
  double Positive(const std::string& key, const char* expected) {
    const toml::node& node = Get(key, expected);
    const auto v = node.value<double>();
    if (!(node.is_floating_point() || node.is_integer()) || !v || !std::isfinite(*v) || !(*v > 0)) {
      Bad(node, key, expected);
    }
    return *v;
  }
  Eigen::Vector3d Vector3(const std::string& key, const char* expected) {
    const toml::node& node = Get(key, expected);
    const toml::array* a = node.as_array();
    if (a == nullptr || a->size() != 3) Bad(node, key, expected);
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      const toml::node& e = *a->get(i);
      const auto x = e.value<double>();
      if (!(e.is_floating_point() || e.is_integer()) || !x || !std::isfinite(*x)) {
        Bad(node, key, expected);
      }
      v(i) = *x;
    }
    return v;
  }
  const toml::table& Table(const std::string& key, const char* expected) {
    const toml::node& node = Get(key, expected);
    if (!node.is_table()) Bad(node, key, expected);
    return *node.as_table();
  }
  const toml::array& ArrayOfTables(const std::string& key, const char* expected) {
    const toml::node& node = Get(key, expected);
    const toml::array* a = node.as_array();
    if (a == nullptr || a->empty() || !a->is_array_of_tables()) Bad(node, key, expected);
    return *a;
  }
  // Rejects the keys that were not read.
  void Finish() const {
    std::string known;
    for (const auto& k : read_) known += (known.empty() ? "" : ", ") + k;
    for (const auto& [k, node] : table_) {
      const std::string name(k.str());
      if (!read_.count(name)) {
        Fail(Where(node) + "unknown key '" + Dotted(name) + "' (expected one of: " + known +
             ")");
      }
    }
  }
  std::string Dotted(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  const toml::node& Get(const std::string& key, const char* expected) {
    read_.insert(key);
    const toml::node* node = table_.get(key);
    if (node == nullptr) {
      Fail(Where(table_) + "missing key '" + Dotted(key) + "': expected " + expected +
           ", got nothing");
    }
    return *node;
  }
  std::string Where(const toml::node& node) const {
    const auto& src = node.source();
    if (src.begin.line == 0) return file_ + ": ";
    return file_ + ":" + std::to_string(src.begin.line) + ":" + std::to_string(src.begin.column) +
           ": ";
  }
  [[noreturn]] void Bad(const toml::node& node, const std::string& key, const char* expected) const {
    Fail(Where(node) + Dotted(key) + ": expected " + expected + ", got " + Show(node));
  }

  const std::string& file_;
  const toml::table& table_;
  std::string path_;
  std::set<std::string> read_;
};

constexpr double kMm = 1e-3;

}  // namespace

double KeyframeKick::duration_s() const {
  double d = 0.0;
  for (const auto& p : phases) d += p.duration_s;
  return d;
}

BezierChain KeyframeKick::KickFootCurve() const {
  std::vector<BezierKeyFrame> frames;
  for (const auto& p : phases) frames.push_back({p.duration_s, p.kick_foot_control_m, p.kick_foot_end_m});
  return BezierChain(kick_foot_start_m, kick_foot_start_velocity_m_s, frames);
}

KeyframeKick ParseKeyframeKick(std::string_view toml_text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    std::string d(e.description());
    for (char& c : d) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    Fail(source + ":" + std::to_string(e.source().begin.line) + ":" +
         std::to_string(e.source().begin.column) + ": TOML syntax error: " + d);
  }
  KeyframeKick kick;
  TableReader top(source, root, "");
  kick.name = top.String("name");
  kick.kick_zero_m = top.Vector3("kick_zero_mm", "an array of 3 numbers (mm)") * kMm;
  {
    TableReader foot(source, top.Table("kick_foot", "a table [kick_foot]"), "kick_foot");
    kick.kick_foot_start_m = foot.Vector3("start_position_mm", "an array of 3 numbers (mm)") * kMm;
    kick.kick_foot_start_velocity_m_s =
        foot.Vector3("start_velocity_mm_s", "an array of 3 numbers (mm/s)") * kMm;
    foot.Finish();
  }
  const toml::array& phases =
      top.ArrayOfTables("phase", "a non-empty array of tables [[phase]]");
  std::set<std::string> names;
  for (size_t i = 0; i < phases.size(); ++i) {
    const std::string path = "phase[" + std::to_string(i) + "]";
    TableReader ph(source, *phases.get(i)->as_table(), path);
    KeyframeKickPhase p;
    p.name = ph.String("name");
    if (!names.insert(p.name).second) {
      const auto& src = phases.get(i)->source();
      Fail(source + ":" + std::to_string(src.begin.line) + ":" + std::to_string(src.begin.column) +
           ": " + path + ".name: expected a name not used by an earlier phase, got the string \"" +
           p.name + "\" again");
    }
    p.duration_s = ph.Positive("duration_s", "a number of seconds > 0");
    TableReader foot(source, ph.Table("kick_foot", "a table [phase.kick_foot]"),
                     path + ".kick_foot");
    p.kick_foot_control_m = foot.Vector3("control_point_mm", "an array of 3 numbers (mm)") * kMm;
    p.kick_foot_end_m = foot.Vector3("end_position_mm", "an array of 3 numbers (mm)") * kMm;
    foot.Finish();
    ph.Finish();
    kick.phases.push_back(p);
  }
  top.Finish();
  return kick;
}

KeyframeKick LoadKeyframeKick(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail("key-frame kick " + path.string() + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseKeyframeKick(ss.str(), path.string());
}

std::filesystem::path DefaultKeyframeKickPath() {
  return std::filesystem::path(KICKBENCH_KICKSTACK_DATA_DIR) / "keyframe_kick.toml";
}

Demonstration SampleKickFootTrajectory(const KeyframeKick& kick, double dt_s) {
  if (!(dt_s > 0)) Fail("key-frame kick: sampling interval expected > 0 s");
  const double duration = kick.duration_s();
  const long steps = std::lround(duration / dt_s);
  if (steps < 2 || std::abs(steps * dt_s - duration) > 1e-9) {
    std::ostringstream os;
    os << "key-frame kick " << kick.name << ": duration expected a whole number (>= 2) of "
       << dt_s << " s steps, got " << duration << " s";
    Fail(os.str());
  }
  const BezierChain curve = kick.KickFootCurve();
  Demonstration demo;
  demo.dt_s = dt_s;
  demo.position.resize(steps + 1, 3);
  demo.velocity.resize(steps + 1, 3);
  demo.acceleration.resize(steps + 1, 3);
  for (long k = 0; k <= steps; ++k) {
    const CurvePoint c = curve.Evaluate(k == steps ? duration : k * dt_s);
    demo.position.row(k) = c.position.transpose();
    demo.velocity.row(k) = c.velocity.transpose();
    demo.acceleration.row(k) = c.acceleration.transpose();
  }
  return demo;
}

}  // namespace kickbench::kickstack
