// Tests of plotting/figure.h: the CSV and script it writes, rendering with and without gnuplot.
#include "plotting/figure.h"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace kickbench::plotting {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("kickbench_plotting_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

std::vector<std::string> Lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

Figure Example() {
  Figure f;
  f.title = "A \"quoted\" title, with comma";
  f.x_label = "time t [s]";
  f.y_label = "x_kick [mm]";
  f.x_column = "t_s";
  f.y_column = "x_mm";
  std::vector<double> t, a, b;
  for (int i = 0; i <= 50; ++i) {
    t.push_back(i * 0.02);
    a.push_back(std::sin(6 * i * 0.02));
    b.push_back(std::cos(6 * i * 0.02));
  }
  f.AddLine("sin, fast", t, a);
  f.AddScatter("cos \"points\"", t, b).color = "#ff0000";
  // A stick figure: two segments separated by NaN.
  f.AddLine("", {0, 0.5, NAN, 0.5, 1.0}, {0, 1, NAN, 1, 0}).dashed = true;
  return f;
}

TEST(FigureTest, WritesCsvWithOneRowPerPoint) {
  const auto dir = TempDir("csv");
  const FigureFiles files = WriteFigure(Example(), dir / "example", RenderOptions{false, ""});
  EXPECT_FALSE(files.png_written);
  EXPECT_EQ(files.message, "rendering disabled");
  const auto lines = Lines(files.csv_path);
  ASSERT_EQ(lines.size(), 1u + 51 + 51 + 5);
  EXPECT_EQ(lines[0], "series,label,t_s,x_mm");
  EXPECT_EQ(lines[1], "0,\"sin, fast\",0,0");
  EXPECT_EQ(lines[52], "1,\"cos \"\"points\"\"\",0,1");
  EXPECT_EQ(lines[1 + 51 + 51 + 2], "2,\"\",nan,nan");
  // Values round-trip to 9 significant digits.
  std::istringstream row(lines[10]);
  std::string series, label, x, y;
  std::getline(row, series, ',');
  std::getline(row, label, ',');
  std::getline(row, label, ',');  // the label contains a comma: two fields
  std::getline(row, x, ',');
  std::getline(row, y, ',');
  EXPECT_NEAR(std::stod(x), 9 * 0.02, 1e-9);
  EXPECT_NEAR(std::stod(y), std::sin(6 * 9 * 0.02), 1e-8);
  // The script reads the CSV and writes the PNG by relative names, and escapes the title.
  const auto script = Lines(files.script_path);
  std::string all;
  for (const auto& l : script) all += l + "\n";
  EXPECT_NE(all.find("set output 'example.png'"), std::string::npos);
  EXPECT_NE(all.find("'example.csv' skip 1"), std::string::npos);
  EXPECT_NE(all.find("set title \"A \\\"quoted\\\" title, with comma\""), std::string::npos);
  EXPECT_NE(all.find("with points lc rgb \"#ff0000\""), std::string::npos);
  EXPECT_NE(all.find("notitle"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(FigureTest, RejectsSeriesOfUnequalLength) {
  Figure f;
  f.AddLine("bad", {1, 2, 3}, {1, 2});
  try {
    WriteFigure(f, TempDir("bad") / "bad", RenderOptions{false, ""});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("series 0 ('bad') expected as many y values as x values "
                                         "(3), got 2"),
              std::string::npos)
        << e.what();
  }
}

TEST(FigureTest, MissingGnuplotIsReportedNotThrown) {
  const auto dir = TempDir("missing");
  RenderOptions options;
  options.gnuplot = "/nonexistent/dir/gnuplot";
  EXPECT_FALSE(FindGnuplot(options).has_value());
  FigureFiles files;
  ASSERT_NO_THROW(files = WriteFigure(Example(), dir / "f", options));
  EXPECT_FALSE(files.png_written);
  EXPECT_NE(files.message.find("gnuplot not found"), std::string::npos) << files.message;
  EXPECT_TRUE(std::filesystem::exists(files.csv_path));
  EXPECT_TRUE(std::filesystem::exists(files.script_path));
  EXPECT_FALSE(std::filesystem::exists(files.png_path));
  std::filesystem::remove_all(dir);
}

TEST(FigureTest, FailingGnuplotIsReported) {
  ASSERT_TRUE(std::filesystem::exists("/bin/false")) << "no /bin/false";
  RenderOptions options;
  options.gnuplot = "/bin/false";
  const auto dir = TempDir("failing");
  const FigureFiles files = WriteFigure(Example(), dir / "f", options);
  EXPECT_FALSE(files.png_written);
  EXPECT_NE(files.message.find("exited with status 1"), std::string::npos) << files.message;
  std::filesystem::remove_all(dir);
}

// gnuplot's cairo terminal exits 0 after a failed write (a full disk) and leaves a truncated
// PNG; a stand-in gnuplot that does just that: the figure is an error, and no PNG is left.
TEST(FigureTest, ATruncatedPngIsAWriteError) {
  const auto dir = TempDir("truncated");
  std::filesystem::create_directories(dir);
  const std::filesystem::path fake = dir / "gnuplot_full_disk.sh";
  std::ofstream(fake) << "#!/bin/sh\nprintf '\\211PNG\\r\\n' > \"${1%.gp}.png\"\n";
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  RenderOptions options;
  options.gnuplot = fake.string();
  try {
    WriteFigure(Example(), dir / "f", options);
    ADD_FAILURE() << "a truncated PNG was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("f.png (gnuplot wrote a truncated file"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "f.png"));
  std::filesystem::remove_all(dir);
}

TEST(FigureTest, RendersPngOfTheRequestedSizeWhenGnuplotExists) {
  ASSERT_TRUE(FindGnuplot()) << "gnuplot is not on PATH (scripts/install_deps.sh installs gnuplot-nox)";
  const auto dir = TempDir("render");
  Figure f = Example();
  f.width_px = 640;
  f.height_px = 480;
  f.equal_aspect = true;
  f.x_range = std::array<double, 2>{0.0, 1.0};
  const FigureFiles files = WriteFigure(f, dir / "rendered");
  ASSERT_TRUE(files.png_written) << files.message;
  EXPECT_TRUE(files.message.empty());
  std::ifstream png(files.png_path, std::ios::binary);
  unsigned char header[24] = {};
  png.read(reinterpret_cast<char*>(header), sizeof header);
  ASSERT_TRUE(png.good());
  const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(kSignature, kSignature + 8, header));
  auto be32 = [&](int at) {
    return (header[at] << 24) | (header[at + 1] << 16) | (header[at + 2] << 8) | header[at + 3];
  };
  EXPECT_EQ(be32(16), 640);  // IHDR width
  EXPECT_EQ(be32(20), 480);  // IHDR height
  // A second write replaces the PNG (an older one is removed first).
  const auto first = std::filesystem::last_write_time(files.png_path);
  const FigureFiles again = WriteFigure(f, dir / "rendered");
  EXPECT_TRUE(again.png_written);
  EXPECT_GE(std::filesystem::last_write_time(again.png_path), first);
  std::filesystem::remove_all(dir);
}

TEST(FigureTest, EmptyFigureStillRenders) {
  ASSERT_TRUE(FindGnuplot()) << "gnuplot is not on PATH (scripts/install_deps.sh installs gnuplot-nox)";
  const auto dir = TempDir("empty");
  Figure f;
  f.title = "nothing";
  const FigureFiles files = WriteFigure(f, dir / "empty");
  EXPECT_TRUE(files.png_written) << files.message;
  std::filesystem::remove_all(dir);
}

TEST(FigureTest, GradientColorSpansViridis) {
  EXPECT_EQ(GradientColor(0.0), "#440154");
  EXPECT_EQ(GradientColor(1.0), "#fde725");
  EXPECT_EQ(GradientColor(0.5), "#21918c");
  EXPECT_EQ(GradientColor(-3.0), GradientColor(0.0));
  EXPECT_EQ(GradientColor(7.0), GradientColor(1.0));
}

}  // namespace
}  // namespace kickbench::plotting
