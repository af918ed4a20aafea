// `kickbench report [--results DIR] [--suites a,b] [--out FILE]`: writes REPORT.md, the
// overview of the experiments' results (engine/overview.h), and REPORT.html beside it (the same
// content with the figures inline, engine/report_html.h), each atomically.
#include <cstdio>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/overview.h"
#include "engine/report_html.h"
#include "stats/csv_table.h"

namespace kickbench::apps {
namespace {

struct ReportOptions {
  std::string results = "results";
  std::string suites;
  std::string out;
};

int RunReport(const ReportOptions& o) {
  engine::OverviewOptions options;
  if (!o.suites.empty()) options.suites = stats::SplitNameList(o.suites);
  const std::string out = o.out.empty() ? o.results + "/REPORT.md" : o.out;
  if (options.date.empty()) options.date = engine::NowUtc();  // the same date in both files
  const std::string markdown = engine::OverviewMarkdown(o.results, options);
  const std::string html = engine::OverviewHtml(o.results, options);
  std::string html_out = out;
  if (html_out.size() > 3 && html_out.substr(html_out.size() - 3) == ".md") html_out.resize(html_out.size() - 3);
  html_out += ".html";
  WriteFileAtomically(out, markdown);
  WriteFileAtomically(html_out, html);
  std::printf("report: wrote %s and %s\n", out.c_str(), html_out.c_str());
  return 0;
}

}  // namespace

void RegisterReportCommand(CLI::App& app, CommandRegistry& registry) {
  static ReportOptions o;
  CLI::App* report = app.add_subcommand(
      "report", "Write REPORT.md, the overview of the experiments' result directories");
  report->add_option("--results", o.results, "Results directory (default: results)");
  report->add_option("--suites", o.suites,
                     "Suite result directories in report order, comma-separated (default: every "
                     "directory with a table.md and summary.json, by name)");
  report->add_option("--out", o.out, "Output file (default: RESULTS/REPORT.md)");
  registry.Add(report, [] { return RunReport(o); });
}

}  // namespace kickbench::apps
