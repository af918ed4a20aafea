// The 3-D view of a trial and `replay trial`: a small suite run, one of its trials replayed with
// the trace (its outcome row byte-identical to the run's trials.csv), and the view rendered in
// headless Chromium at three slider times: the robot drawn, the picture changing, the ball
// visible where the trace has it. The browser part skips (GTEST_SKIP) only when no chromium is
// installed (scripts/install_deps.sh installs Debian's for the tests).
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "stats/csv_table.h"
#include "tests/apps/cli_test_util.h"

namespace kickbench::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ReadAll;
using testing::RunResult;

const char* kSuite = R"([suite]
name = "viewsuite"
trials = 2
seed = 11

[[conditions]]
name = "dmp_left"
kick = "dmp"
leg = "left"
trace = true
)";

// The chromium to use: $KICKBENCH_CHROMIUM, else chromium or chromium-browser on PATH; "" if none.
std::string FindChromium() {
  if (const char* env = std::getenv("KICKBENCH_CHROMIUM"); env != nullptr && *env != '\0') return env;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path == nullptr ? "" : path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    for (const char* name : {"chromium", "chromium-browser"}) {
      const fs::path p = fs::path(dir) / name;
      if (::access(p.c_str(), X_OK) == 0) return p.string();
    }
  }
  return "";
}

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;  // (height x width x 4)
  const unsigned char* At(int x, int y) const { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
};

// Decodes a PNG with libpng (an independent reader: the page never sees it).
Image ReadPng(const fs::path& path) {
  Image img;
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return img;
  png.format = PNG_FORMAT_RGBA;
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  img.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, img.rgba.data(), 0, nullptr)) img = Image{};
  png_image_free(&png);
  return img;
}

class ViewCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("kickbench_view_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "suite.toml") << kSuite;
    run_ = Run("run '" + (dir_ / "suite.toml").string() + "' --out '" + (dir_ / "results").string() + "' --threads 2");
    replay_ = Run("replay trial --suite '" + (dir_ / "suite.toml").string() + "' --condition dmp_left --trial 1 --trials-csv '" +
                  (dir_ / "results/trials.csv").string() + "' --out '" + Trial1().string() + "'");
    report_ = Run("report --results '" + dir_.string() + "' --suites results");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  // Where the replayed trial goes: beside the run's condition, where the report finds it.
  static fs::path Trial1() { return dir_ / "results/dmp_left/trial_1"; }

  static testing::RunResult Run(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string command =
        "'" + testing::Binary() + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
    const int status = std::system(command.c_str());
    testing::RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = ReadAll(out);
    r.err = ReadAll(err);
    return r;
  }

  // Renders `url` in headless Chromium: a screenshot into `png` and the DOM after the scripts ran.
  static std::string Render(const std::string& chromium, const std::string& url, const fs::path& png) {
    const fs::path dom = png.string() + ".dom.html";
    const fs::path profile = dir_ / ("profile_" + png.stem().string());
    const std::string command = "'" + chromium + "' --headless --no-sandbox --disable-gpu --hide-scrollbars "
                                "--force-device-scale-factor=1 --window-size=1280,900 --user-data-dir='" +
                                profile.string() + "' --screenshot='" + png.string() + "' --dump-dom '" + url + "' >'" +
                                dom.string() + "' 2>/dev/null";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    return ReadAll(dom);
  }

  // The JSON of the page's #kb-probe element in a dumped DOM.
  static nlohmann::json Probe(const std::string& dom) {
    static const std::regex kProbe(R"re(<pre id="kb-probe">([^<]*)</pre>)re");
    std::smatch m;
    if (!std::regex_search(dom, m, kProbe)) return nullptr;
    std::string text = m[1];
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{{"&quot;", "\""}, {"&amp;", "&"}}) {
      for (size_t p = text.find(from); p != std::string::npos; p = text.find(from, p + 1)) text.replace(p, from.size(), to);
    }
    return nlohmann::json::parse(text, nullptr, false);
  }

  void CheckReplayedRow();
  void CheckViewInChromium(const std::string& chromium);
  void CheckReportHtml(const std::string& chromium);
  void CheckVideo();

  static fs::path dir_;
  static testing::RunResult run_, replay_, report_;
};
fs::path ViewCliTest::dir_;
testing::RunResult ViewCliTest::run_, ViewCliTest::replay_, ViewCliTest::report_;

void ViewCliTest::CheckReplayedRow() {
  ASSERT_EQ(run_.exit_code, 0) << run_.out << run_.err;
  ASSERT_EQ(replay_.exit_code, 0) << replay_.out << replay_.err;
  EXPECT_THAT(replay_.out, HasSubstr("identical to"));
  // The row, compared here independently of the command's own comparison.
  const std::string trials = ReadAll(dir_ / "results/trials.csv");
  const std::string replayed = ReadAll(Trial1() / "trial.csv");
  const std::string header = trials.substr(0, trials.find('\n') + 1);
  ASSERT_EQ(replayed.substr(0, header.size()), header);
  const std::string row = replayed.substr(header.size());
  ASSERT_FALSE(row.empty());
  std::istringstream lines(trials);
  std::string line, recorded;
  while (std::getline(lines, line)) {
    if (line.rfind("dmp_left,1,", 0) == 0) recorded = line + "\n";
  }
  EXPECT_EQ(row, recorded);
  for (const char* f : {"trace.csv", "view.html", "zmp_x.png", "robot_side.png"}) {
    EXPECT_TRUE(fs::exists(Trial1() / f)) << f;
  }
  // The view of the replayed trial is the trace's (the run traced trial 0, not trial 1).
  EXPECT_NE(ReadAll(Trial1() / "trace.csv"), ReadAll(dir_ / "results/dmp_left/trace.csv"));
}

void ViewCliTest::CheckViewInChromium(const std::string& chromium) {
  ASSERT_EQ(replay_.exit_code, 0) << replay_.out << replay_.err;
  const stats::CsvTable trial = stats::CsvTable::Parse(ReadAll(Trial1() / "trial.csv"), "trial.csv");
  const double contact = trial.Number(0, trial.ColumnIndex("contact_time_s"));
  ASSERT_GT(contact, 0.5);
  const stats::CsvTable trace = stats::CsvTable::Parse(ReadAll(Trial1() / "trace.csv"), "trace.csv");
  const Eigen::VectorXd t = trace.NumericColumn("t_s");
  // Standing, at the first contact, and 0.4 s after it (the ball rolling away).
  const std::vector<double> times = {0.3, contact, contact + 0.4};
  std::vector<Image> shots;
  std::vector<nlohmann::json> probes;
  // The three renderings run at once (each chromium its own profile).
  std::vector<std::future<std::string>> doms;
  for (size_t i = 0; i < times.size(); ++i) {
    const fs::path png = dir_ / ("shot" + std::to_string(i) + ".png");
    const std::string url = "file://" + (Trial1() / "view.html").string() + "?t=" + std::to_string(times[i]);
    doms.push_back(std::async(std::launch::async, [=] { return Render(chromium, url, png); }));
  }
  for (size_t i = 0; i < times.size(); ++i) {
    const fs::path png = dir_ / ("shot" + std::to_string(i) + ".png");
    const nlohmann::json probe = Probe(doms[i].get());
    ASSERT_TRUE(probe.is_object()) << "no #kb-probe in the DOM at time " << times[i];
    probes.push_back(probe);
    shots.push_back(ReadPng(png));
    ASSERT_EQ(shots.back().width, 1280) << png;
    ASSERT_EQ(shots.back().height, 900) << png;
  }
  const nlohmann::json& area = probes[0]["scene_px"];
  const int x0 = area["x"].get<double>(), y0 = area["y"].get<double>();
  const int w = area["w"].get<double>(), h = area["h"].get<double>();
  ASSERT_GT(w, 400);
  ASSERT_GT(h, 300);
  for (size_t i = 0; i < shots.size(); ++i) {
    const Image& img = shots[i];
    const nlohmann::json& p = probes[i];
    // The slider's time: the trace's cycle at or after the time asked for.
    int k = 0;
    while (k + 1 < t.size() && t[k] < times[i] - 1e-9) ++k;
    EXPECT_NEAR(p["t"].get<double>(), t[k], 1e-6);
    // The robot is drawn: grey pixels (the links' colours, neither the green carpet nor the blue
    // sky) in the scene.
    int robot = 0;
    for (int y = y0; y < y0 + h; ++y) {
      for (int x = x0; x < x0 + w; ++x) {
        const unsigned char* c = img.At(x, y);
        const int lo = std::min({c[0], c[1], c[2]}), hi = std::max({c[0], c[1], c[2]});
        if (hi - lo < 24 && lo > 60 && hi < 235) ++robot;
      }
    }
    EXPECT_GT(robot, 3000) << "time " << times[i];
    // The ball where the trace has it: the page's ball is the trace's, and the screenshot is
    // ball orange at the centre the page projected it to.
    const double bx = trace.Number(k, trace.ColumnIndex("ball_x_m"));
    const double by = trace.Number(k, trace.ColumnIndex("ball_y_m"));
    EXPECT_NEAR(p["ball_m"][0].get<double>(), bx, 1e-4) << "time " << times[i];
    EXPECT_NEAR(p["ball_m"][1].get<double>(), by, 1e-4) << "time " << times[i];
    ASSERT_TRUE(p["ball_px"].is_object()) << "ball behind the camera at time " << times[i];
    const int cx = std::lround(p["ball_px"]["x"].get<double>()), cy = std::lround(p["ball_px"]["y"].get<double>());
    const double r = p["ball_px"]["r"].get<double>();
    EXPECT_GT(r, 3.0);
    ASSERT_TRUE(cx >= x0 && cx < x0 + w && cy >= y0 && cy < y0 + h) << "ball outside the scene at time " << times[i];
    int orange = 0, total = 0;
    const int rr = std::max(1, static_cast<int>(0.6 * r));
    for (int y = cy - rr; y <= cy + rr; ++y) {
      for (int x = cx - rr; x <= cx + rr; ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > rr * rr) continue;
        const unsigned char* c = img.At(x, y);
        ++total;
        if (c[0] > 200 && c[1] > 70 && c[1] < 170 && c[2] < 70) ++orange;
      }
    }
    EXPECT_GT(orange, 0.8 * total) << "time " << times[i] << ": ball not visible at (" << cx << ", " << cy << ")";
    std::printf("time %.2f s: phase %s, robot pixels %d, ball at (%d, %d) r %.1f px, %d/%d orange\n", times[i],
                p["phase"].get<std::string>().c_str(), robot, cx, cy, r, orange, total);
  }
  // It moves: the scene's pixels differ between the times, and the ball has moved on screen.
  for (size_t a = 0; a < shots.size(); ++a) {
    for (size_t b = a + 1; b < shots.size(); ++b) {
      int differ = 0;
      for (int y = y0; y < y0 + h; ++y) {
        for (int x = x0; x < x0 + w; ++x) {
          const unsigned char *p = shots[a].At(x, y), *q = shots[b].At(x, y);
          if (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 30) ++differ;
        }
      }
      std::printf("times %.2f and %.2f s: %d of %d scene pixels differ\n", times[a], times[b], differ, w * h);
      EXPECT_GT(differ, w * h / 100) << times[a] << " vs " << times[b];
    }
  }
  const double moved = std::hypot(probes[2]["ball_px"]["x"].get<double>() - probes[0]["ball_px"]["x"].get<double>(),
                                  probes[2]["ball_px"]["y"].get<double>() - probes[0]["ball_px"]["y"].get<double>());
  EXPECT_GT(moved, 10.0);
  EXPECT_NE(probes[0]["phase"], probes[1]["phase"]);
}

void ViewCliTest::CheckReportHtml(const std::string& chromium) {
  ASSERT_EQ(report_.exit_code, 0) << report_.out << report_.err;
  const std::string html = ReadAll(dir_ / "REPORT.html");
  ASSERT_FALSE(html.empty());
  EXPECT_FALSE(fs::exists(dir_ / "REPORT.html.tmp"));
  // Static: no script, nothing fetched from a network.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  static const std::regex kRef(R"re((src|href)="([^"]*)")re");
  int images = 0, links = 0;
  for (std::sregex_iterator it(html.begin(), html.end(), kRef), end; it != end; ++it) {
    const std::string ref = (*it)[2];
    EXPECT_EQ(ref.find("://"), std::string::npos) << ref;
    if (ref[0] == '#') continue;
    EXPECT_TRUE(fs::exists(dir_ / ref)) << ref;
    ((*it)[1] == "src" ? images : links)++;
  }
  EXPECT_GE(images, 5);  // rest positions, zmp_x, zmp_y, robot_side, robot_front
  // The table's row links the condition's rest-position figure, its trial-0 view and the
  // replayed trial's view.
  EXPECT_THAT(html, HasSubstr("href=\"#results/dmp_left/rest_positions.png\""));
  EXPECT_THAT(html, HasSubstr("href=\"results/dmp_left/view.html\""));
  EXPECT_THAT(html, HasSubstr("href=\"results/dmp_left/trial_1/view.html\""));
  EXPECT_THAT(html, HasSubstr("id=\"results/dmp_left/rest_positions.png\""));
  EXPECT_THAT(html, HasSubstr("Notable trials"));
  if (chromium.empty()) return;
  // In the browser: every image loaded (the page with a probe script appended, in the same
  // directory so that the relative paths are the same).
  std::string probe = html;
  probe.insert(probe.rfind("</body>"),
               "<script>window.addEventListener('load', () => { const imgs = [...document.images];"
               "const bad = imgs.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.getAttribute('src'));"
               "const p = document.createElement('pre'); p.id = 'kb-images';"
               "p.textContent = JSON.stringify({total: imgs.length, bad}); document.body.appendChild(p); });</script>");
  std::ofstream(dir_ / "REPORT_probe.html") << probe;
  const std::string dom = Render(chromium, "file://" + (dir_ / "REPORT_probe.html").string(), dir_ / "report.png");
  static const std::regex kImages(R"re(<pre id="kb-images">([^<]*)</pre>)re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, kImages)) << dom.substr(0, 500);
  std::string text = m[1];
  for (size_t p = text.find("&quot;"); p != std::string::npos; p = text.find("&quot;")) text.replace(p, 6, "\"");
  const nlohmann::json loaded = nlohmann::json::parse(text);
  EXPECT_EQ(loaded["total"].get<int>(), images);
  EXPECT_TRUE(loaded["bad"].empty()) << loaded.dump();
  std::printf("REPORT.html: %d of %d images loaded in chromium\n", images - static_cast<int>(loaded["bad"].size()),
              loaded["total"].get<int>());
}

// The video (`view --video`, ffmpeg): the frames it says, decoded back by ffmpeg, and the first
// and a late frame differ (the robot has kicked, the ball rolled).
void ViewCliTest::CheckVideo() {
  const fs::path mp4 = dir_ / "video/trial_1.mp4";
  const RunResult r = Run("view '" + (Trial1() / "trace.csv").string() + "' --no-html --video '" + mp4.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(\((\d+) frames)"))) << r.out;
  const int frames = std::stoi(m[1]);
  const int rows = stats::CsvTable::Parse(ReadAll(Trial1() / "trace.csv"), "trace.csv").num_rows();
  EXPECT_EQ(frames, (rows + 1) / 2);
  const fs::path count = dir_ / "video/count.txt";
  ASSERT_EQ(std::system(("ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
                         "-of csv=p=0 '" + mp4.string() + "' > '" + count.string() + "'").c_str()), 0);
  EXPECT_EQ(std::stoi(ReadAll(count)), frames);
  for (const int n : {0, frames - 1}) {
    ASSERT_EQ(std::system(("ffmpeg -v error -y -i '" + mp4.string() + "' -vf 'select=eq(n\\," + std::to_string(n) +
                           ")' -vframes 1 '" + (dir_ / ("video/frame" + std::to_string(n) + ".png")).string() + "'").c_str()),
              0);
  }
  const Image first = ReadPng(dir_ / "video/frame0.png");
  const Image last = ReadPng(dir_ / ("video/frame" + std::to_string(frames - 1) + ".png"));
  ASSERT_EQ(first.width, 640);
  ASSERT_EQ(last.width, 640);
  int differ = 0, orange = 0;
  for (int y = 0; y < first.height; ++y) {
    for (int x = 0; x < first.width; ++x) {
      const unsigned char *p = first.At(x, y), *q = last.At(x, y);
      if (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 30) ++differ;
      if (p[0] > 200 && p[1] > 70 && p[1] < 170 && p[2] < 70) ++orange;  // the ball in the first frame
    }
  }
  std::printf("video: %d frames, %d of %d pixels differ between the first and the last, %d ball pixels in the first\n",
              frames, differ, first.width * first.height, orange);
  EXPECT_GT(differ, first.width * first.height / 200);
  EXPECT_GT(orange, 50);
}

// One process does it all (ctest runs each test in a process of its own, so separate tests would
// each run the suite again): the replayed row, REPORT.html, and the browser's renderings.
TEST_F(ViewCliTest, ReplayTheViewInChromiumAndReportHtml) {
  CheckReplayedRow();
  const std::string chromium = FindChromium();
  CheckReportHtml(chromium);
  // The video beside the browser's renderings (its future waits for it however the test ends).
  std::future<void> video;
  if (std::system("command -v ffmpeg > /dev/null 2>&1") == 0) {
    video = std::async(std::launch::async, [this] { CheckVideo(); });
  } else {
    std::printf("no ffmpeg: the video is not checked (scripts/install_deps.sh installs it)\n");
  }
  if (chromium.empty()) GTEST_SKIP() << "no chromium installed (scripts/install_deps.sh installs it)";
  CheckViewInChromium(chromium);
}

class ReplayTrialCliTest : public testing::CliTest {};

// Input errors: one line, exit 2, nothing written (no trial runs: every check comes first).
TEST_F(ReplayTrialCliTest, InputErrorsAreOneLineAndWriteNothing) {
  const std::string suite = Write("suite.toml", kSuite);
  const std::string out = (dir_ / "bad").string();
  for (const auto& [args, fragment] : std::vector<std::pair<std::string, std::string>>{
           {"--condition nope --trial 0", "option --condition: expected a condition of suite"},
           {"--condition dmp_left --trial 2", "option --trial: expected a trial index in [0, 1]"},
           {"--condition dmp_left --seed 12345", "option --seed: expected the seed of one of the 2 trials"},
           {"--condition dmp_left", "expected one of --trial, --seed or --notable, got none"},
           {"--condition dmp_left --trial 0 --notable", "expected one of --trial, --seed or --notable, got more than one"},
           {"--condition dmp_left --notable", "option --notable: expected a trials.csv"},
           {"--condition dmp_left --trial 0 --trials-csv /nonexistent.csv", "option --trials-csv: /nonexistent.csv"}}) {
    const RunResult r = Run("replay trial --suite '" + suite + "' " + args + " --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << args << r.out << r.err;
    EXPECT_THAT(r.err, HasSubstr(fragment)) << args;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

}  // namespace
}  // namespace kickbench::apps
