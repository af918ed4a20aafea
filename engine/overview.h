// results/REPORT.md, the overview of `make experiments`: assembled by the program from the
// result directories the experiments left (the foundation checks, every suite's table.md, the
// DMP figures, the motor experiments, the kick with the identified motor model, the release
// gate's demonstration (scripts/gate_demo.sh)). A part whose
// directory is missing is left out, so the report always says only what was run.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace kickbench::engine {

struct OverviewOptions {
  // The suites' result directories (names under the results directory), in report order.
  // Empty: every directory that holds a suite's table.md and summary.json, by name.
  std::vector<std::string> suites;
  std::string written_by = "make experiments";
  std::string date;  // UTC, ISO 8601; empty: now
};

// The time now, UTC, ISO 8601 (the report's date when none is given).
std::string NowUtc();

// The suites OverviewOptions::suites defaults to.
std::vector<std::string> DiscoverSuites(const std::filesystem::path& results);

// The Markdown of REPORT.md for the results directory `results`. Throws std::invalid_argument
// naming the file when a part's directory is there but one of its files is not.
std::string OverviewMarkdown(const std::filesystem::path& results, const OverviewOptions& options);

}  // namespace kickbench::engine
