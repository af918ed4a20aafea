// REPORT.md is assembled from what the result directories hold: a suite's figure links are
// made relative to the results directory, parts that were not run are left out, and a part
// whose directory is there without its files is an error naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include "engine/overview.h"
#include "engine/report_html.h"
#include "engine/trial_replay.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

class Overview : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("kb_overview_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    Write(dir_ / "table3/table.md", "## Table 3\n\n![dmp_left](dmp_left/rest_positions.png)\n"
                                    "![abs](/abs/x.png) [web](http://x/y.png)\n");
    Write(dir_ / "table3/summary.json", "{}");
    Write(dir_ / "alpha/table.md", "## Alpha\n");
    Write(dir_ / "alpha/summary.json", "{}");
    Write(dir_ / "no_summary/table.md", "## not a suite\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Overview, DiscoversSuitesByNameAndRewritesTheirFigureLinks) {
  EXPECT_EQ(DiscoverSuites(dir_), (std::vector<std::string>{"alpha", "table3"}));
  OverviewOptions options;
  options.date = "2026-01-01T00:00:00Z";
  const std::string md = OverviewMarkdown(dir_, options);
  EXPECT_NE(md.find("on 2026-01-01T00:00:00Z."), std::string::npos);
  EXPECT_NE(md.find("](table3/dmp_left/rest_positions.png)"), std::string::npos) << md;
  EXPECT_NE(md.find("](/abs/x.png)"), std::string::npos) << md;        // absolute: kept
  EXPECT_NE(md.find("](http://x/y.png)"), std::string::npos) << md;    // a URL: kept
  EXPECT_LT(md.find("## Alpha"), md.find("## Table 3"));
  EXPECT_EQ(md.find("not a suite"), std::string::npos);
  EXPECT_EQ(md.find("## Foundation"), std::string::npos);  // not run: left out
  EXPECT_EQ(md.find("## Motor model"), std::string::npos);
}

TEST_F(Overview, TheGivenSuiteOrderIsKept) {
  OverviewOptions options;
  options.suites = {"table3", "alpha"};
  const std::string md = OverviewMarkdown(dir_, options);
  EXPECT_LT(md.find("## Table 3"), md.find("## Alpha"));
}

TEST_F(Overview, APartWithoutItsFilesNamesTheMissingFile) {
  fs::create_directories(dir_ / "motor");
  try {
    OverviewMarkdown(dir_, {});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("motor/delay/delay.md"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OverviewMarkdown(dir_ / "missing", {}), std::invalid_argument);
}

// REPORT.html: the Markdown's headings, tables, code, lists and images as HTML, escaped; a
// table row naming a condition gets the links row_links gives it for the rest-position
// figure that follows the table.
TEST(MarkdownToHtml, ConvertsTheReportsMarkdownAndLinksConditionRows) {
  const std::string md =
      "# Title <x>\n\ntext with `a<b` and **bold** and [a link](b/c.html)\n\n"
      "| condition | n |\n|---|---:|\n| `dmp_left` | 30 |\n| other | 2 |\n\n"
      "```\nfenced <pre>\n```\n- item one\n- item two\n\n"
      "![dmp_left](t3/dmp_left/rest_positions.png)\n";
  std::vector<std::pair<std::string, std::string>> asked;
  const std::string html = MarkdownToHtml(md, "T", [&](const std::string& c, const std::string& f) {
    asked.emplace_back(c, f);
    return std::string("<a href=\"#") + f + "\">fig</a>";
  });
  EXPECT_NE(html.find("<h1>Title &lt;x&gt;</h1>"), std::string::npos) << html;
  EXPECT_NE(html.find("<code>a&lt;b</code>"), std::string::npos) << html;
  EXPECT_NE(html.find("<b>bold</b>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"b/c.html\">a link</a>"), std::string::npos);
  EXPECT_NE(html.find("<th>condition</th><th>n</th>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td><code>dmp_left</code><a href=\"#t3/dmp_left/rest_positions.png\">fig</a></td><td>30</td>"),
            std::string::npos) << html;
  EXPECT_NE(html.find("<td>other</td>"), std::string::npos);
  ASSERT_EQ(asked.size(), 1u);  // only the row that names a condition
  EXPECT_EQ(asked[0].first, "dmp_left");
  EXPECT_NE(html.find("<pre>fenced &lt;pre&gt;\n</pre>"), std::string::npos) << html;
  EXPECT_NE(html.find("<li>item two</li>"), std::string::npos);
  EXPECT_NE(html.find("<div id=\"t3/dmp_left/rest_positions.png\"><img src=\"t3/dmp_left/rest_positions.png\""),
            std::string::npos) << html;
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

// The notable trials of a condition: shortest, median (the lower of an even count), longest,
// first fall; other conditions' rows ignored.
TEST(NotableTrials, ShortestMedianLongestAndTheFirstFall) {
  const std::string csv =
      "condition,trial,fell,distance_m\n"
      "a,0,0,4.0\na,1,1,0.5\nb,0,0,9.0\na,2,0,5.5\na,3,1,3.0\na,4,0,5.5\n";
  const std::vector<NotableTrial> n = NotableTrials(csv, "trials.csv", "a");
  ASSERT_EQ(n.size(), 4u);
  EXPECT_EQ(n[0].what, "shortest");
  EXPECT_EQ(n[0].index, 1);
  EXPECT_EQ(n[1].what, "median");  // sorted 0.5, 3.0, 4.0, 5.5, 5.5: the third
  EXPECT_EQ(n[1].index, 0);
  EXPECT_EQ(n[2].what, "longest");  // a tie: the lower index
  EXPECT_EQ(n[2].index, 2);
  EXPECT_EQ(n[3].what, "fell");
  EXPECT_EQ(n[3].index, 1);
  EXPECT_TRUE(NotableTrials(csv, "trials.csv", "none").empty());
  EXPECT_EQ(NotableTrials(csv, "trials.csv", "b").size(), 3u);  // no fall
  EXPECT_THROW(NotableTrials("condition,trial\na,0\n", "x.csv", "a"), std::invalid_argument);
}

}  // namespace
}  // namespace kickbench::engine
