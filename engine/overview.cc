#include "engine/overview.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "engine/files.h"
#include "engine/trial_replay.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& path) { return ReadFileOrThrow(path.string(), "report part"); }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The first `n` lines of `text`, each ending in a newline.
std::string Head(const std::string& text, size_t n) {
  std::string out;
  const std::vector<std::string> lines = Lines(text);
  for (size_t i = 0; i < std::min(n, lines.size()); ++i) out += lines[i] + "\n";
  return out;
}

// The lines of `text` up to and including its first empty line (a Markdown table's block).
std::string FirstBlock(const std::string& text) {
  std::string out;
  for (const std::string& line : Lines(text)) {
    out += line + "\n";
    if (line.empty()) break;
  }
  return out;
}

// The first line of `text` that starts with `prefix`, or "" if none does.
std::string FirstLineStartingWith(const std::string& text, const std::string& prefix) {
  for (const std::string& line : Lines(text)) {
    if (line.rfind(prefix, 0) == 0) return line;
  }
  return "";
}

// The first line of `text` that contains `needle`, or "".
std::string FirstLineContaining(const std::string& text, const std::string& needle) {
  for (const std::string& line : Lines(text)) {
    if (line.find(needle) != std::string::npos) return line;
  }
  return "";
}

// Files of `dir` whose name ends in `extension`, by name.
std::vector<fs::path> FilesWithExtension(const fs::path& dir, const std::string& extension) {
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == extension) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string Fenced(const std::string& text) { return "```\n" + text + "```\n"; }

}  // namespace

std::string NowUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

namespace {

void Foundation(const fs::path& dir, std::ostream& md) {
  md << "\n## Foundation: the NAO V5 standing in Bullet, the SPL ball\n\n"
     << "Robot description at the zero pose (results/foundation/robot_info_zero.json):\n\n"
     << Fenced(Head(Read(dir / "robot_info_zero.txt"), 5)) << "\n"
     << "Standing 10 s from the stand pose with default sensor noise, ball rolled at 2 m/s\n"
     << "(trace: results/foundation/standing_10s_trace.csv):\n\n"
     << Fenced(Read(dir / "standing_10s.txt")) << "\n"
     << "Ball rolled without slip (configured rolling deceleration 0.3 m/s^2), 3 s each:\n\n";
  std::string rolls;
  std::vector<fs::path> files;
  for (const fs::path& f : FilesWithExtension(dir, ".txt")) {
    if (f.filename().string().rfind("ball_roll_", 0) == 0) files.push_back(f);
  }
  if (fs::exists(dir / "ball_slide_3ms.txt")) files.push_back(dir / "ball_slide_3ms.txt");
  for (const fs::path& f : files) {
    std::string name = f.stem().string();
    name.resize(std::max<size_t>(name.size(), 22), ' ');
    rolls += name + " " + FirstLineStartingWith(Read(f), "ball:") + "\n";
  }
  md << Fenced(rolls);
}

// A suite's table.md with its figure links made relative to the results directory.
void SuiteTable(const fs::path& dir, const std::string& name, std::ostream& md) {
  static const std::regex kLocalPng(R"(\]\(([^)/#][^):]*\.(png|html))\))");
  md << "\n" << std::regex_replace(Read(dir / "table.md"), kLocalPng, "](" + name + "/$1)");
}

// Each condition's notable trials (engine/trial_replay.h) with the command that runs one again
// with its 3-D view, linked to the view when it was (<condition>/trial_<i>/view.html).
void NotableTrialsList(const fs::path& dir, const std::string& name, std::ostream& md) {
  std::vector<std::string> conditions;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_directory() && fs::exists(e.path() / "trials.csv")) conditions.push_back(e.path().filename().string());
  }
  if (conditions.empty()) return;
  std::sort(conditions.begin(), conditions.end());
  std::string suite_path = "SUITE.toml";
  try {
    const nlohmann::json summary = nlohmann::json::parse(Read(dir / "summary.json"));
    if (summary.contains("context") && summary["context"].contains("suite")) {
      suite_path = summary["context"]["suite"].value("path", suite_path);
    }
  } catch (const nlohmann::json::exception&) {
  }
  std::string list;
  for (const std::string& c : conditions) {
    const fs::path csv = dir / c / "trials.csv";
    const std::vector<NotableTrial> notable = NotableTrials(Read(csv), csv.string(), c);
    if (notable.empty()) continue;
    list += "- `" + c + "`:";
    for (size_t i = 0; i < notable.size(); ++i) {
      const NotableTrial& t = notable[i];
      const std::string trial = "trial " + std::to_string(t.index);
      const std::string view = name + "/" + c + "/trial_" + std::to_string(t.index) + "/view.html";
      list += std::string(i ? "," : "") + " " + t.what + " " +
              (fs::exists(dir / c / ("trial_" + std::to_string(t.index)) / "view.html") ? "[" + trial + "](" + view + ")" : trial) +
              Format(" (%.3f m)", t.distance_m);
    }
    list += "\n";
  }
  if (list.empty()) return;
  md << "\nNotable trials (`kickbench replay trial --suite " << suite_path
     << " --condition NAME --trial I` runs one again, bit for bit, with its trace and 3-D view; "
        "`--notable` runs these):\n\n"
     << list;
}

void DmpFigures(const fs::path& dir, std::ostream& md) {
  md << "\n## DMP figures (the paper's Figs. 4 and 5)\n\n";
  for (const fs::path& png : FilesWithExtension(dir, ".png")) {
    md << "![" << png.stem().string() << "](dmp_figures/" << png.filename().string() << ")\n";
  }
}

void Motor(const fs::path& dir, std::ostream& md) {
  md << "\n## Motor model (the paper's Sect. 2: Fig. 1, Tables 1 and 2, Fig. 2)\n\n"
     << "All on the suspended simulated robot (torso held, legs hanging free); the simulated\n"
     << "servo plays the NAO motor. Details: docs/motor_model.md; data in results/motor/.\n\n"
     << "### Motor response delay (Fig. 1), encoder noise as configured\n\n"
     << Read(dir / "delay/delay.md") << "\n"
     << "![Fig. 1](motor/delay/fig1_delay_histogram.png)\n"
     << "![Fig. 1 zoom](motor/delay/fig1_delay_40ms.png)\n\n"
     << "Without encoder noise (quantisation only; all 11 motors move in each trial):\n\n"
     << FirstBlock(Read(dir / "delay_noise_free/delay.md")) << "\n"
     << "### PT2 model fit and evaluation (Tables 1 and 2, Fig. 2)\n\n"
     << Read(dir / "evaluate/evaluation.md") << "\n";
  for (const fs::path& png : FilesWithExtension(dir / "evaluate", ".png")) {
    md << "![" << png.stem().string() << "](motor/evaluate/" << png.filename().string() << ")\n";
  }
  md << "\nSensitivity: the same with 50 Bullet solver iterations (default: "
        "WorldConfig::solver_iterations),\nTables 1 and 2:\n\n"
     << Read(dir / "evaluate_50_iterations/table1.md") << "\n"
     << Read(dir / "evaluate_50_iterations/table2.md") << "\n"
     << "Tables 1 and 2 here compare a PT2 model with a simulated plant whose servos are PT2-like by\n"
     << "construction (harness/actuator.h): a self-consistency check of the identification, not a\n"
     << "measurement of a real NAO's motors.\n";
}

void KickWithIdentifiedMotor(const fs::path& results, std::ostream& md) {
  const fs::path dir = results / "kick_identified_motor";
  md << "\n## The kick with the identified motor model\n\n"
     << "Table 3's DMP left kick (seed 1, 30 kicks) with the ZMP estimator's PT2 model taken from\n"
     << "`motor fit` (results/motor/pt2_robot0.toml) instead of the PT2 model equivalent to the\n"
     << "plant's own servos (results/table3/dmp_left):\n\n"
     << Fenced("identified PT2 model:\n" + Head(Read(dir / "kick.txt"), 2)) << "\n";
  if (!fs::exists(results / "table3/table.md")) return;
  const std::string table = Read(results / "table3/table.md");
  md << "The plant-equivalent PT2 model (Table 3's row):\n\n";
  for (const std::string& line : {FirstLineStartingWith(table, "| condition"),
                                  FirstLineStartingWith(table, "|---"),
                                  FirstLineContaining(table, "`dmp_left`")}) {
    if (!line.empty()) md << line << "\n";
  }
}

}  // namespace

std::vector<std::string> DiscoverSuites(const fs::path& results) {
  std::vector<std::string> suites;
  if (!fs::is_directory(results)) return suites;
  for (const fs::directory_entry& e : fs::directory_iterator(results)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && name[0] != '.' && fs::exists(e.path() / "table.md") &&
        fs::exists(e.path() / "summary.json")) {
      suites.push_back(name);
    }
  }
  std::sort(suites.begin(), suites.end());
  return suites;
}

std::string OverviewMarkdown(const fs::path& results, const OverviewOptions& options) {
  if (!fs::is_directory(results)) {
    throw std::invalid_argument("report: results directory " + results.string() +
                                ": expected a directory, it does not exist");
  }
  std::ostringstream md;
  md << "# kickbench results\n\n"
     << "Written by `" << options.written_by << "` (" << CodeVersion() << " (" << BuildType() << ")) on "
     << (options.date.empty() ? NowUtc() : options.date) << ".\n";
  if (fs::is_directory(results / "foundation")) Foundation(results / "foundation", md);
  for (const std::string& name : options.suites.empty() ? DiscoverSuites(results) : options.suites) {
    SuiteTable(results / name, name, md);
    NotableTrialsList(results / name, name, md);
  }
  if (fs::is_directory(results / "dmp_figures")) DmpFigures(results / "dmp_figures", md);
  if (fs::is_directory(results / "motor")) Motor(results / "motor", md);
  if (fs::exists(results / "kick_identified_motor/kick.txt")) KickWithIdentifiedMotor(results, md);
  // The release gate on the physics (scripts/gate_demo.sh), when it was run.
  if (fs::exists(results / "gate_demo/summary.md")) md << "\n" << Read(results / "gate_demo/summary.md");
  // Measured data replayed in simulation (scripts/replay_demo.sh), when it was run.
  if (fs::exists(results / "replay_demo/summary.md")) md << "\n" << Read(results / "replay_demo/summary.md");
  // The discrepancy workflow on the paper's data (scripts/discrepancy_paper.sh) and its battery
  // (make battery), when they were run.
  if (fs::exists(results / "discrepancy_paper/summary.md")) md << "\n" << Read(results / "discrepancy_paper/summary.md");
  if (fs::exists(results / "discrepancy_battery/battery.md")) {
    std::string battery = Read(results / "discrepancy_battery/battery.md");
    battery.replace(0, battery.find('\n'), "## The discrepancy workflow's battery (make battery)");
    md << "\n" << battery;
  }
  return md.str();
}

}  // namespace kickbench::engine
