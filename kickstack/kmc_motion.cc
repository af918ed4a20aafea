#include "kickstack/kmc_motion.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "text/echo.h"

namespace kickbench::kickstack {
namespace {

[[noreturn]] void Fail(const std::string& message) { throw std::invalid_argument(message); }

constexpr int kMaxPhaseDuration_ms = 10000;   // as the key-frame kick: a phase of at most 10 s
constexpr int kMaxMotionDuration_ms = 60000;  // and at most 60 s in all
constexpr int kMaxPhases = 10000;
constexpr int kMaxDepth = 16;

// ---- syntax: the configuration map as a tree ----

struct Node {
  enum class Kind { kLiteral, kRecord, kArray };
  Kind kind = Kind::kLiteral;
  std::string literal;  // kLiteral
  std::string key;           // an entry of a record: its key
  std::vector<Node> entries;  // kRecord, in file order (a vector of pairs would hold an incomplete type)
  std::vector<Node> items;    // kArray
  int line = 0;
};

std::string Describe(const Node& n) {
  switch (n.kind) {
    case Node::Kind::kLiteral: return text::Quote(n.literal);
    case Node::Kind::kRecord: return "a record {...}";
    case Node::Kind::kArray: return "an array of " + std::to_string(n.items.size());
  }
  return "?";
}

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  struct Token {
    enum class Kind { kEnd, kPunct, kWord } kind = Kind::kEnd;
    std::string text;
    int line = 0;
  };

  const Token& Peek() {
    if (!has_peek_) {
      peek_ = Read();
      has_peek_ = true;
    }
    return peek_;
  }
  Token Take() {
    Peek();
    has_peek_ = false;
    return peek_;
  }
  [[noreturn]] void FailAt(int line, const std::string& what, const Token& got) const {
    const std::string g = got.kind == Token::Kind::kEnd ? "the end of the file" : text::Quote(got.text);
    Fail(source_ + ":" + std::to_string(line) + ": syntax: expected " + what + ", got " + g);
  }

 private:
  Token Read() {
    SkipSpaceAndComments();
    Token t;
    t.line = line_;
    if (pos_ >= text_.size()) return t;
    const char c = text_[pos_];
    if (std::string_view("={}[];,").find(c) != std::string_view::npos) {
      t.kind = Token::Kind::kPunct;
      t.text = std::string(1, c);
      ++pos_;
      return t;
    }
    t.kind = Token::Kind::kWord;
    if (c == '"') {  // a quoted string (B-Human's strings); kept without the quotes
      ++pos_;
      while (pos_ < text_.size() && text_[pos_] != '"') {
        if (text_[pos_] == '\n') ++line_;
        if (text_[pos_] == '\\' && pos_ + 1 < text_.size()) ++pos_;
        t.text += text_[pos_++];
      }
      if (pos_ >= text_.size()) {
        Fail(source_ + ":" + std::to_string(t.line) + ": syntax: expected a closing '\"', got the end of the file");
      }
      ++pos_;
      return t;
    }
    while (pos_ < text_.size()) {
      const char d = text_[pos_];
      if (std::isspace(static_cast<unsigned char>(d)) || std::string_view("={}[];,\"").find(d) != std::string_view::npos ||
          (d == '/' && pos_ + 1 < text_.size() && (text_[pos_ + 1] == '/' || text_[pos_ + 1] == '*'))) {
        break;
      }
      t.text += d;
      ++pos_;
    }
    return t;
  }

  void SkipSpaceAndComments() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*') {
        const int start = line_;
        pos_ += 2;
        while (pos_ + 1 < text_.size() && !(text_[pos_] == '*' && text_[pos_ + 1] == '/')) {
          if (text_[pos_] == '\n') ++line_;
          ++pos_;
        }
        if (pos_ + 1 >= text_.size()) {
          Fail(source_ + ":" + std::to_string(start) + ": syntax: expected '*/' closing the comment, got the end of the file");
        }
        pos_ += 2;
      } else {
        break;
      }
    }
  }

  std::string_view text_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_ = 1;
  bool has_peek_ = false;
  Token peek_;
};

using Token = Lexer::Token;

Node ParseValue(Lexer& lex, int depth);

// Entries up to `close` ('}' or the end of the file for the top level).
Node ParseRecordBody(Lexer& lex, int line, bool top, int depth) {
  Node n;
  n.kind = Node::Kind::kRecord;
  n.line = line;
  std::set<std::string> keys;
  for (;;) {
    const Token& t = lex.Peek();
    if (top && t.kind == Token::Kind::kEnd) return n;
    if (!top && t.kind == Token::Kind::kPunct && t.text == "}") {
      lex.Take();
      return n;
    }
    const Token key = lex.Take();
    if (key.kind != Token::Kind::kWord) lex.FailAt(key.line, top ? "a key" : "a key or '}'", key);
    const Token eq = lex.Take();
    if (eq.kind != Token::Kind::kPunct || eq.text != "=") lex.FailAt(eq.line, "'=' after '" + text::Echo(key.text) + "'", eq);
    Node value = ParseValue(lex, depth + 1);
    const Token semi = lex.Take();
    if (semi.kind != Token::Kind::kPunct || semi.text != ";") {
      lex.FailAt(semi.line, "';' after the value of '" + text::Echo(key.text) + "'", semi);
    }
    if (!keys.insert(key.text).second) {
      lex.FailAt(key.line, "each key once in a record ('" + text::Echo(key.text) + "' again)", key);
    }
    value.key = key.text;
    n.entries.push_back(std::move(value));
  }
}

Node ParseValue(Lexer& lex, int depth) {
  const Token t = lex.Take();
  if (depth > kMaxDepth) lex.FailAt(t.line, "records and arrays nested at most 16 deep", t);
  if (t.kind == Token::Kind::kWord) {
    Node n;
    n.literal = t.text;
    n.line = t.line;
    return n;
  }
  if (t.kind == Token::Kind::kPunct && t.text == "{") return ParseRecordBody(lex, t.line, false, depth);
  if (t.kind == Token::Kind::kPunct && t.text == "[") {
    Node n;
    n.kind = Node::Kind::kArray;
    n.line = t.line;
    if (lex.Peek().kind == Token::Kind::kPunct && lex.Peek().text == "]") {
      lex.Take();
      return n;
    }
    for (;;) {
      n.items.push_back(ParseValue(lex, depth + 1));
      const Token sep = lex.Take();
      if (sep.kind == Token::Kind::kPunct && sep.text == "]") return n;
      if (sep.kind != Token::Kind::kPunct || sep.text != ",") lex.FailAt(sep.line, "',' or ']' in the array", sep);
      if (lex.Peek().kind == Token::Kind::kPunct && lex.Peek().text == "]") {  // trailing comma
        lex.Take();
        return n;
      }
    }
  }
  lex.FailAt(t.line, "a value (a number, a word, '{' or '[')", t);
}

// ---- schema ----

// Reads a record's entries by key, records which were read, and fails with the file, line,
// dotted key, expectation and the value found.
class RecordReader {
 public:
  RecordReader(const std::string& source, const Node& node, std::string path)
      : source_(source), node_(node), path_(std::move(path)) {}

  bool Has(const std::string& key) const { return Find(key) != nullptr; }
  const Node& Get(const std::string& key) const {
    const Node* n = Find(key);
    if (!n) {
      Fail(source_ + ":" + std::to_string(node_.line) + ": key '" + Dotted(key) + "': expected a value (the key is missing)");
    }
    read_.insert(key);
    return *n;
  }
  [[noreturn]] void FailAt(const Node& n, const std::string& key, const std::string& expected) const {
    Fail(source_ + ":" + std::to_string(n.line) + ": key '" + Dotted(key) + "': expected " + expected + ", got " +
         Describe(n));
  }
  double Number(const std::string& key) const {
    const Node& n = Get(key);
    if (n.kind != Node::Kind::kLiteral) FailAt(n, key, "a number");
    double v = 0;
    const char* b = n.literal.data();
    const char* e = b + n.literal.size();
    if (b != e && *b == '+') ++b;
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) FailAt(n, key, "a number");
    return v;
  }
  double NumberInRange(const std::string& key, double lo, double hi) const {
    const double v = Number(key);
    if (!(v >= lo && v <= hi)) FailAt(Get(key), key, "a number in [" + text::Number(lo) + ", " + text::Number(hi) + "]");
    return v;
  }
  int Integer(const std::string& key, int lo, int hi) const {
    const double v = Number(key);
    if (v != std::floor(v) || v < lo || v > hi) {
      FailAt(Get(key), key, "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(v);
  }
  bool Boolean(const std::string& key) const {
    const Node& n = Get(key);
    if (n.kind != Node::Kind::kLiteral || (n.literal != "true" && n.literal != "false")) FailAt(n, key, "true or false");
    return n.literal == "true";
  }
  // {x = ..; y = ..; (z = ..;)} with exactly these keys.
  Eigen::Vector3d Vector(const std::string& key, int dims, double bound) const {
    const Node& n = Get(key);
    const std::string expected = dims == 3 ? "{x = ..; y = ..; z = ..;}" : "{x = ..; y = ..;}";
    if (n.kind != Node::Kind::kRecord) FailAt(n, key, expected);
    const RecordReader r(source_, n, Dotted(key));
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    const char* names[] = {"x", "y", "z"};
    for (int i = 0; i < dims; ++i) v[i] = r.NumberInRange(names[i], -bound, bound);
    r.RejectUnknown();
    return v;
  }
  const Node& Array(const std::string& key) const {
    const Node& n = Get(key);
    if (n.kind != Node::Kind::kArray) FailAt(n, key, "an array [...]");
    return n;
  }
  void RejectUnknown() const {
    for (const Node& value : node_.entries) {
      if (read_.count(value.key)) continue;
      std::string known;
      for (const Node& v : node_.entries) {
        if (read_.count(v.key)) known += (known.empty() ? "" : ", ") + v.key;
      }
      Fail(source_ + ":" + std::to_string(value.line) + ": key '" + Dotted(value.key) +
           "': expected a key of the format (one of " + known + "), got an unknown key");
    }
  }
  std::string Dotted(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& source() const { return source_; }

 private:
  const Node* Find(const std::string& key) const {
    for (const Node& v : node_.entries) {
      if (v.key == key) return &v;
    }
    return nullptr;
  }
  const std::string& source_;
  const Node& node_;
  std::string path_;
  mutable std::set<std::string> read_;
};

constexpr double kMaxLength_mm = 10000.0;  // 10 m: any NAO motion
constexpr double kMaxAngle_rad = 100.0;    // angles are clamped to the joints later

constexpr const char* kChannelKeys[kNumKmcChannels] = {
    "leftFootTra", "leftFootRot", "rightFootTra", "rightFootRot", "leftArmTra",
    "leftHandRot", "rightArmTra", "rightHandRot", "comTra",      "headTra"};

bool IsRotation(int c) { return c == 1 || c == 3 || c == 5 || c == 7 || c == 9; }

std::string Format(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

const char* KmcChannelKey(KmcChannel channel) { return kChannelKeys[static_cast<int>(channel)]; }

int KmcMotion::duration_ms() const {
  int d = 0;
  for (const KmcPhase& p : phases) d += p.duration_ms;
  return d;
}

bool KmcMotion::KicksWithLeftFoot() const {
  if (stand_left) return !*stand_left;
  constexpr int kLeft = static_cast<int>(KmcChannel::kLeftFootTra), kRight = static_cast<int>(KmcChannel::kRightFootTra);
  double left_up = 0, right_up = 0;
  for (const KmcPhase& p : phases) {
    const double dz = p.points[kLeft][1].z() - p.points[kRight][1].z();
    left_up = std::max(left_up, dz);
    right_up = std::max(right_up, -dz);
  }
  return left_up > 5.0 && left_up > right_up;
}

KmcMotion ParseKmc(std::string_view text, const std::string& source) {
  Lexer lex(text, source);
  const Node root = ParseRecordBody(lex, 1, true, 0);
  const RecordReader top(source, root, "");
  KmcMotion m;
  m.source = source;
  m.name = std::filesystem::path(source).stem().string();
  m.foot_origin_mm = top.Vector("footOrigin", 3, kMaxLength_mm);
  m.foot_rot_origin_rad = top.Vector("footRotOrigin", 3, kMaxAngle_rad);
  m.arm_origin_mm = top.Vector("armOrigin", 3, kMaxLength_mm);
  m.hand_rot_origin_rad = top.Vector("handRotOrigin", 3, kMaxAngle_rad);
  m.com_origin_mm = top.Vector("comOrigin", 2, kMaxLength_mm).head<2>();
  m.head_origin_rad = top.Vector("headOrigin", 2, kMaxAngle_rad).head<2>();
  m.kpx = top.NumberInRange("kpx", -1e3, 1e3);
  m.kix = top.NumberInRange("kix", -1e3, 1e3);
  m.kdx = top.NumberInRange("kdx", -1e3, 1e3);
  m.kpy = top.NumberInRange("kpy", -1e3, 1e3);
  m.kiy = top.NumberInRange("kiy", -1e3, 1e3);
  m.kdy = top.NumberInRange("kdy", -1e3, 1e3);
  // The 2014 release streams preview and autoComTra; later releases dropped them (no
  // automatic CoM reference): absent, they take those releases' behaviour.
  if (top.Has("preview")) m.preview = top.Integer("preview", 1, 1000);
  m.loop = top.Boolean("loop");
  if (top.Has("autoComTra")) m.auto_com_tra = top.Boolean("autoComTra");
  m.ignore_head = top.Boolean("ignoreHead");
  if (top.Has("standLeft")) m.stand_left = top.Boolean("standLeft");  // 2016 and later
  if (top.Has("boostAngles")) {  // 2016-2019: extra joint offsets per phase; only none is supported
    const Node& b = top.Array("boostAngles");
    if (!b.items.empty()) top.FailAt(b, "boostAngles", "an empty array [] (joint boosts are not supported)");
  }
  const Node& phases = top.Array("phaseParameters");
  if (phases.items.empty() || phases.items.size() > static_cast<size_t>(kMaxPhases)) {
    top.FailAt(phases, "phaseParameters", "an array of 1 to 10000 phases {...}");
  }
  for (size_t k = 0; k < phases.items.size(); ++k) {
    const Node& pn = phases.items[k];
    const std::string path = "phaseParameters[" + std::to_string(k) + "]";
    if (pn.kind != Node::Kind::kRecord) {
      Fail(source + ":" + std::to_string(pn.line) + ": key '" + path + "': expected a phase {...}, got " + Describe(pn));
    }
    const RecordReader r(source, pn, path);
    KmcPhase p;
    p.line = pn.line;
    p.duration_ms = r.Integer("duration", 1, kMaxPhaseDuration_ms);
    for (int c = 0; c < kNumKmcChannels; ++c) {
      const int dims = c >= kNumKmcLimbs ? 2 : 3;
      const double bound = IsRotation(c) ? kMaxAngle_rad : kMaxLength_mm;
      p.points[c][0] = r.Vector(std::string(kChannelKeys[c]) + "1", dims, bound);
      p.points[c][1] = r.Vector(std::string(kChannelKeys[c]) + "2", dims, bound);
    }
    p.odometry_offset = r.Vector("odometryOffset", 3, kMaxLength_mm);
    r.RejectUnknown();
    m.phases.push_back(p);
  }
  if (top.Has("numberOfPhases")) {  // the 2014 release writes it; it must agree
    const int n = top.Integer("numberOfPhases", 1, kMaxPhases);
    if (n != static_cast<int>(m.phases.size())) {
      top.FailAt(top.Get("numberOfPhases"), "numberOfPhases",
                 "the number of phases in phaseParameters (" + std::to_string(m.phases.size()) + ")");
    }
  }
  top.RejectUnknown();
  if (m.duration_ms() > kMaxMotionDuration_ms) {
    Fail(source + ":" + std::to_string(phases.line) + ": key 'phaseParameters': expected phases of at most 60000 ms in all, got " +
         std::to_string(m.duration_ms()) + " ms");
  }
  return m;
}

KmcMotion LoadKmc(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) Fail("kick file " + text::Quote(path.string()) + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseKmc(ss.str(), path.string());
}

std::string WriteKmc(const KmcMotion& m) {
  std::ostringstream os;
  const auto v3 = [](const Eigen::Vector3d& v) {
    return "{x = " + Format(v.x()) + "; y = " + Format(v.y()) + "; z = " + Format(v.z()) + ";}";
  };
  const auto v2 = [](const Eigen::Vector3d& v) { return "{x = " + Format(v.x()) + "; y = " + Format(v.y()) + ";}"; };
  const auto v2d = [&](const Eigen::Vector2d& v) { return v2(Eigen::Vector3d(v.x(), v.y(), 0)); };
  os << "footOrigin = " << v3(m.foot_origin_mm) << ";\n";
  os << "footRotOrigin = " << v3(m.foot_rot_origin_rad) << ";\n";
  os << "armOrigin = " << v3(m.arm_origin_mm) << ";\n";
  os << "handRotOrigin = " << v3(m.hand_rot_origin_rad) << ";\n";
  os << "comOrigin = " << v2d(m.com_origin_mm) << ";\n";
  os << "headOrigin = " << v2d(m.head_origin_rad) << ";\n";
  os << "kpx = " << Format(m.kpx) << ";\nkix = " << Format(m.kix) << ";\nkdx = " << Format(m.kdx) << ";\n";
  os << "kpy = " << Format(m.kpy) << ";\nkiy = " << Format(m.kiy) << ";\nkdy = " << Format(m.kdy) << ";\n";
  os << "preview = " << m.preview << ";\n";
  os << "loop = " << (m.loop ? "true" : "false") << ";\n";
  os << "autoComTra = " << (m.auto_com_tra ? "true" : "false") << ";\n";
  os << "ignoreHead = " << (m.ignore_head ? "true" : "false") << ";\n";
  if (m.stand_left) os << "standLeft = " << (*m.stand_left ? "true" : "false") << ";\n";
  os << "numberOfPhases = " << m.phases.size() << ";\n";
  os << "phaseParameters = [\n";
  for (size_t k = 0; k < m.phases.size(); ++k) {
    const KmcPhase& p = m.phases[k];
    os << "  {\n    duration = " << p.duration_ms << ";\n";
    for (int c = 0; c < kNumKmcChannels; ++c) {
      for (int i = 0; i < 2; ++i) {
        os << "    " << kChannelKeys[c] << (i + 1) << " = " << (c >= kNumKmcLimbs ? v2(p.points[c][i]) : v3(p.points[c][i]))
           << ";\n";
      }
    }
    os << "    odometryOffset = " << v3(p.odometry_offset) << ";\n  }" << (k + 1 < m.phases.size() ? "," : "") << "\n";
  }
  os << "];\n";
  return os.str();
}

KmcOrigins FileOrigins(const KmcMotion& m) {
  const auto mirror_t = [](const Eigen::Vector3d& v) { return Eigen::Vector3d(v.x(), -v.y(), v.z()); };
  const auto mirror_r = [](const Eigen::Vector3d& v) { return Eigen::Vector3d(-v.x(), v.y(), -v.z()); };
  KmcOrigins o;
  o[static_cast<int>(KmcChannel::kLeftFootTra)] = m.foot_origin_mm;
  o[static_cast<int>(KmcChannel::kRightFootTra)] = mirror_t(m.foot_origin_mm);
  o[static_cast<int>(KmcChannel::kLeftFootRot)] = m.foot_rot_origin_rad;
  o[static_cast<int>(KmcChannel::kRightFootRot)] = mirror_r(m.foot_rot_origin_rad);
  o[static_cast<int>(KmcChannel::kLeftArmTra)] = m.arm_origin_mm;
  o[static_cast<int>(KmcChannel::kRightArmTra)] = mirror_t(m.arm_origin_mm);
  o[static_cast<int>(KmcChannel::kLeftHandRot)] = m.hand_rot_origin_rad;
  o[static_cast<int>(KmcChannel::kRightHandRot)] = mirror_r(m.hand_rot_origin_rad);
  o[static_cast<int>(KmcChannel::kCom)] = Eigen::Vector3d(m.com_origin_mm.x(), m.com_origin_mm.y(), 0);
  o[static_cast<int>(KmcChannel::kHead)] = Eigen::Vector3d(m.head_origin_rad.x(), m.head_origin_rad.y(), 0);
  return o;
}

KmcTrajectory::KmcTrajectory(const KmcMotion& motion, const KmcOrigins& origins) {
  if (motion.phases.empty()) Fail("kmc " + motion.source + ": no phases");
  start_s_.push_back(0.0);
  for (const KmcPhase& p : motion.phases) {
    durations_s_.push_back(p.duration_ms / 1000.0);
    start_s_.push_back(start_s_.back() + durations_s_.back());
  }
  for (int c = 0; c < kNumKmcChannels; ++c) {
    Eigen::Vector3d origin = origins[c];
    if (IsPlanarKmcChannel(static_cast<KmcChannel>(c))) origin.z() = 0;
    for (size_t k = 0; k < motion.phases.size(); ++k) {
      CubicBezier s;
      s.duration_s = durations_s_[k];
      if (k == 0) {
        s.p[0] = s.p[1] = origin;  // starts at rest at the origin
      } else {
        const CubicBezier& prev = segments_[c].back();
        s.p[0] = prev.p[3];
        // The release's factor d_{k-1} / d_k (calcControlPoints), integer ms as in the file.
        const double factor = static_cast<double>(motion.phases[k - 1].duration_ms) / motion.phases[k].duration_ms;
        s.p[1] = prev.p[3] + factor * (prev.p[3] - prev.p[2]);
      }
      s.p[2] = motion.phases[k].points[c][0];
      s.p[3] = motion.phases[k].points[c][1];
      segments_[c].push_back(s);
    }
  }
}

KmcTrajectory KmcTrajectory::NextLoop(const KmcMotion& motion, const Eigen::Vector2d& head_origin) const {
  KmcOrigins o;
  for (int c = 0; c < kNumKmcChannels; ++c) o[c] = segments_[c].back().p[3];
  // The CoM starts at the last phase's comTra end (it is that already); the head at its angles.
  o[static_cast<int>(KmcChannel::kHead)] = Eigen::Vector3d(head_origin.x(), head_origin.y(), 0);
  return KmcTrajectory(motion, o);
}

CurvePoint KmcTrajectory::At(KmcChannel channel, int phase, double u) const {
  const CubicBezier& s = segment(channel, phase);
  return s.Evaluate(std::clamp(u, 0.0, 1.0) * s.duration_s);
}

CurvePoint KmcTrajectory::AtTime(KmcChannel channel, double t_s) const {
  t_s = std::clamp(t_s, 0.0, duration_s());
  const auto it = std::upper_bound(start_s_.begin() + 1, start_s_.end() - 1, t_s);
  const int k = static_cast<int>(it - start_s_.begin()) - 1;
  return segments_[static_cast<int>(channel)][k].Evaluate(t_s - start_s_[k]);
}

const CubicBezier& KmcTrajectory::segment(KmcChannel channel, int phase) const {
  return segments_[static_cast<int>(channel)].at(phase);
}

void KmcTrajectory::SetEndPoint(KmcChannel channel, int phase, const Eigen::Vector3d& point) {
  std::vector<CubicBezier>& s = segments_[static_cast<int>(channel)];
  CubicBezier& k = s.at(phase);
  const Eigen::Vector3d diff = k.p[3] - point;
  k.p[3] -= diff;
  k.p[2] -= diff;
  if (phase + 1 < static_cast<int>(s.size())) {
    CubicBezier& next = s[phase + 1];
    next.p[0] = k.p[3];
    next.p[1] = k.p[3] + (next.duration_s / k.duration_s) * (k.p[3] - k.p[2]);
  }
}

const Eigen::Vector3d& KmcTrajectory::end(KmcChannel channel) const {
  return segments_[static_cast<int>(channel)].back().p[3];
}

KmcPhaseClock::KmcPhaseClock(const KmcTrajectory& trajectory, Mode mode, double cycle_s)
    : trajectory_(&trajectory), mode_(mode), cycle_s_(cycle_s) {
  if (!(cycle_s > 0)) Fail("kmc phase clock: cycle expected > 0 s");
}

bool KmcPhaseClock::Next() {
  if (done_) return false;
  ++cycle_;
  const int n = trajectory_->num_phases();
  if (mode_ == Mode::kBHuman) {
    // The time since the stamp, in whole cycles as the frame clock ticks.
    double since_s = (cycle_ - stamp_cycle_) * cycle_s_;
    if (since_s > trajectory_->phase_duration_s(phase_) + 1e-12) {
      ++phase_;
      stamp_cycle_ = cycle_;
      since_s = 0;
      if (phase_ >= n) {
        phase_ = n - 1;
        fraction_ = 1.0;
        done_ = true;
        return false;
      }
    }
    fraction_ = since_s / trajectory_->phase_duration_s(phase_);
    return true;
  }
  const double t = cycle_ * cycle_s_;
  if (t > trajectory_->duration_s() + 1e-9) {
    phase_ = n - 1;
    fraction_ = 1.0;
    done_ = true;
    return false;
  }
  double start = 0;
  int k = 0;
  while (k + 1 < n && t >= start + trajectory_->phase_duration_s(k) - 1e-12) start += trajectory_->phase_duration_s(k++);
  phase_ = k;
  fraction_ = std::min(1.0, (t - start) / trajectory_->phase_duration_s(k));
  return true;
}

const char* KmcPhaseClockName(KmcPhaseClock::Mode mode) {
  return mode == KmcPhaseClock::Mode::kBHuman ? "bhuman" : "continuous";
}

}  // namespace kickbench::kickstack
