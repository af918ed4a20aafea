#include "engine/measured_data.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include "engine/files.h"
#include "stats/csv_table.h"
#include "stats/csv_writer.h"

#include "text/echo.h"

namespace kickbench::engine {
namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& expected, const std::string& got) {
  throw std::invalid_argument(where + ": expected " + expected + ", got " + got);
}

std::string At(const stats::CsvTable& t, int row, const std::string& column) {
  return t.source() + ":" + std::to_string(t.LineOfRow(row)) + ": column " + text::Quote(column);
}

// Strictly increasing times in column t_s; at least `min_rows` rows.
Eigen::VectorXd Times(const stats::CsvTable& t, int min_rows) {
  if (t.num_rows() < min_rows) {
    Fail(t.source(), "at least " + std::to_string(min_rows) + " rows", std::to_string(t.num_rows()));
  }
  const Eigen::VectorXd times = t.NumericColumn("t_s");
  for (int i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1])) {
      Fail(At(t, i, "t_s"), "a time after the previous row's " + Format("%.9g", times[i - 1]), Format("%.9g", times[i]));
    }
  }
  return times;
}

void RejectOtherColumns(const stats::CsvTable& t, const std::set<std::string>& allowed, const std::string& expected) {
  for (const std::string& c : t.column_names()) {
    if (!allowed.count(c)) Fail(t.source() + ": column " + text::Quote(c), expected, "an unknown column");
  }
}

}  // namespace

std::vector<MeasuredKick> ParseMeasuredKicks(const std::string& text, const std::string& source) {
  const stats::CsvTable t = stats::CsvTable::Parse(text, source);
  RejectOtherColumns(t, {"condition", "ball_rest_x_m", "ball_rest_y_m", "fell", "ball_start_x_m", "ball_start_y_m"},
                     "one of condition, ball_rest_x_m, ball_rest_y_m, fell, ball_start_x_m, ball_start_y_m");
  if (t.num_rows() < 1) Fail(source, "at least one kick", "no rows");
  const int c = t.ColumnIndex("condition");
  const Eigen::MatrixXd rest = t.NumericColumns({"ball_rest_x_m", "ball_rest_y_m"});
  const bool has_fell = t.HasColumn("fell");
  const bool has_start = t.HasColumn("ball_start_x_m") || t.HasColumn("ball_start_y_m");
  const Eigen::MatrixXd start = has_start ? t.NumericColumns({"ball_start_x_m", "ball_start_y_m"}) : Eigen::MatrixXd();
  std::vector<MeasuredKick> out;
  for (int i = 0; i < t.num_rows(); ++i) {
    MeasuredKick k;
    k.condition = t.Cell(i, c);
    if (k.condition.empty()) Fail(At(t, i, "condition"), "a condition name", "an empty cell");
    k.p_Rest = rest.row(i).transpose();
    if (has_fell) {
      const std::string& f = t.Cell(i, t.ColumnIndex("fell"));
      if (f != "0" && f != "1" && f != "false" && f != "true") Fail(At(t, i, "fell"), "0, 1, false or true", text::Quote(f));
      k.has_fell = true;
      k.fell = f == "1" || f == "true";
    }
    if (has_start) {
      k.has_start = true;
      k.p_Start = start.row(i).transpose();
    }
    out.push_back(k);
  }
  return out;
}

std::vector<MeasuredKick> ReadMeasuredKicks(const std::string& path) {
  return ParseMeasuredKicks(ReadFileOrThrow(path, "kick outcomes"), path);
}

std::string MeasuredKicksCsv(const std::vector<MeasuredKick>& kicks) {
  stats::CsvWriter csv;
  for (const MeasuredKick& k : kicks) {
    csv.Text("condition", k.condition);
    csv.Number("ball_rest_x_m", k.p_Rest.x(), "%.4f");
    csv.Number("ball_rest_y_m", k.p_Rest.y(), "%.4f");
    if (k.has_fell) csv.Integer("fell", k.fell ? 1 : 0);
    if (k.has_start) {
      csv.Number("ball_start_x_m", k.p_Start.x(), "%.4f");
      csv.Number("ball_start_y_m", k.p_Start.y(), "%.4f");
    }
    csv.EndRow();
  }
  return csv.str();
}

const char* RigName(Rig rig) { return rig == Rig::kSuspended ? "suspended" : "standing"; }

JointLog ParseJointLog(const std::string& text_in, const std::string& source, const robot_model::RobotModel& model) {
  // Comment lines (`# key: value`) become blank lines, so line numbers stay the file's.
  std::string text;
  JointLog log;
  size_t pos = 0;
  int line = 0;
  while (pos < text_in.size()) {
    size_t end = text_in.find('\n', pos);
    if (end == std::string::npos) end = text_in.size();
    std::string l = text_in.substr(pos, end - pos);
    ++line;
    if (!l.empty() && l[0] == '#') {
      const size_t colon = l.find(':');
      std::string key = colon == std::string::npos ? "" : l.substr(1, colon - 1);
      std::string value = colon == std::string::npos ? "" : l.substr(colon + 1);
      const auto trim = [](std::string s) {
        const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
        return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
      };
      key = trim(key);
      value = trim(value);
      if (key == "rig") {
        if (value == "suspended") log.rig = Rig::kSuspended;
        else if (value == "standing") log.rig = Rig::kStanding;
        else Fail(source + ":" + std::to_string(line) + ": comment 'rig'", "suspended or standing", text::Quote(value));
      }
      l.clear();
    }
    text += l + "\n";
    pos = end + 1;
  }
  const stats::CsvTable t = stats::CsvTable::Parse(text, source);
  std::set<std::string> seen;
  for (const std::string& c : t.column_names()) {
    if (c == "t_s") continue;
    const bool cmd = c.rfind("cmd_", 0) == 0, meas = c.rfind("meas_", 0) == 0;
    const size_t prefix = cmd ? 4 : 5;
    if ((!cmd && !meas) || c.size() < prefix + 5 || c.substr(c.size() - 4) != "_rad") {
      Fail(source + ": column " + text::Quote(c), "t_s, cmd_<Joint>_rad or meas_<Joint>_rad", text::Quote(c));
    }
    const std::string joint = c.substr(prefix, c.size() - prefix - 4);
    if (!model.FindJoint(joint)) Fail(source + ": column " + text::Quote(c), "a joint of the model", text::Quote(joint));
    if (seen.insert(joint).second) log.joints.push_back(joint);
  }
  if (log.joints.empty()) Fail(source, "cmd_<Joint>_rad and meas_<Joint>_rad columns", "none");
  for (const std::string& j : log.joints) {
    for (const char* kind : {"cmd_", "meas_"}) {
      if (!t.HasColumn(kind + j + "_rad")) Fail(source, "a column " + std::string(kind) + j + "_rad beside the other", "none");
    }
  }
  log.t = Times(t, 2);
  const double period = model.actuation().control_period;
  for (int i = 1; i < log.t.size(); ++i) {
    if (std::abs(log.t[i] - log.t[i - 1] - period) > 0.01 * period) {
      Fail(At(t, i, "t_s"), "rows at the control period " + Format("%g", period) + " s",
           "an interval of " + Format("%.6g", log.t[i] - log.t[i - 1]) + " s");
    }
  }
  log.cmd.resize(t.num_rows(), log.joints.size());
  log.meas.resize(t.num_rows(), log.joints.size());
  for (size_t j = 0; j < log.joints.size(); ++j) {
    log.cmd.col(j) = t.NumericColumn("cmd_" + log.joints[j] + "_rad");
    log.meas.col(j) = t.NumericColumn("meas_" + log.joints[j] + "_rad");
  }
  return log;
}

JointLog ReadJointLog(const std::string& path, const robot_model::RobotModel& model) {
  return ParseJointLog(ReadFileOrThrow(path, "joint log"), path, model);
}

std::string JointLogCsv(const JointLog& log) {
  stats::CsvWriter csv;
  for (int i = 0; i < log.t.size(); ++i) {
    csv.Number("t_s", log.t[i], "%.3f");
    for (size_t j = 0; j < log.joints.size(); ++j) {
      csv.Number("cmd_" + log.joints[j] + "_rad", log.cmd(i, j), "%.6f");
      csv.Number("meas_" + log.joints[j] + "_rad", log.meas(i, j), "%.6f");
    }
    csv.EndRow();
  }
  return "# rig: " + std::string(RigName(log.rig)) + "\n" + csv.str();
}

BallTrack ParseBallTrack(const std::string& text, const std::string& source) {
  const stats::CsvTable t = stats::CsvTable::Parse(text, source);
  RejectOtherColumns(t, {"t_s", "ball_x_m", "ball_y_m"}, "one of t_s, ball_x_m, ball_y_m");
  BallTrack track;
  track.p = t.NumericColumns({"ball_x_m", "ball_y_m"});
  track.t = Times(t, 5);
  return track;
}

BallTrack ReadBallTrack(const std::string& path) { return ParseBallTrack(ReadFileOrThrow(path, "ball track"), path); }

std::string BallTrackCsv(const BallTrack& track) {
  stats::CsvWriter csv;
  for (int i = 0; i < track.t.size(); ++i) {
    csv.Number("t_s", track.t[i], "%.4f");
    csv.Number("ball_x_m", track.p(i, 0), "%.4f");
    csv.Number("ball_y_m", track.p(i, 1), "%.4f");
    csv.EndRow();
  }
  return csv.str();
}

}  // namespace kickbench::engine
