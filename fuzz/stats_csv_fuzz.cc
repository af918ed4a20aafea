// Fuzz target: the numeric CSV of `kickbench stats` (stats::CsvTable through the reports
// royston, shapiro and kicks, as the command runs them).
#include "engine/stats_report.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kickbench::engine::StatsOptions o;
  o.file = kickbench::fuzz::WritePrivateFile("stats.csv", kickbench::fuzz::Text(data, size));
  kickbench::fuzz::ExpectReadOrInputError([&] { kickbench::engine::RoystonReport(o); });
  kickbench::fuzz::ExpectReadOrInputError([&] { kickbench::engine::ShapiroReport(o); });
  o.test = "sf";
  kickbench::fuzz::ExpectReadOrInputError([&] { kickbench::engine::ShapiroReport(o); });
  kickbench::fuzz::ExpectReadOrInputError([&] { kickbench::engine::KickStatisticsReport(o); });
  return 0;
}
