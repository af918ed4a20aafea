#include "engine/demonstration_file.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "stats/csv_table.h"
#include "stats/csv_writer.h"

#include "text/echo.h"

namespace kickbench::engine {
namespace {

const std::vector<std::string> kPosition = {"x_m", "y_m", "z_m"};
const std::vector<std::string> kVelocity = {"vx_m_s", "vy_m_s", "vz_m_s"};
const std::vector<std::string> kAcceleration = {"ax_m_s2", "ay_m_s2", "az_m_s2"};

// The three columns of `names` if the table has all of them, an empty matrix if it has none;
// an error naming the first missing one otherwise.
Eigen::MatrixXd OptionalColumns(const stats::CsvTable& t, const std::vector<std::string>& names) {
  int present = 0;
  for (const std::string& n : names) present += t.HasColumn(n) ? 1 : 0;
  if (present == 0) return {};
  if (present < 3) t.NumericColumns(names);  // throws "missing column" naming it
  return t.NumericColumns(names);
}

}  // namespace

kickstack::Demonstration ReadDemonstrationCsv(const std::string& path) {
  const stats::CsvTable t = stats::CsvTable::ReadFile(path);
  const Eigen::VectorXd time = t.NumericColumn("t_s");
  kickstack::Demonstration demo;
  demo.position = t.NumericColumns(kPosition);
  demo.velocity = OptionalColumns(t, kVelocity);
  demo.acceleration = OptionalColumns(t, kAcceleration);
  if (demo.acceleration.size() != 0 && demo.velocity.size() == 0) {
    throw std::invalid_argument(path + ": accelerations need the velocity columns too (" + kVelocity[0] + ", " +
                                kVelocity[1] + ", " + kVelocity[2] + ")");
  }
  if (t.num_rows() < 3) {
    throw std::invalid_argument(path + ": expected at least 3 samples, got " + std::to_string(t.num_rows()));
  }
  if (time[0] != 0.0) {
    throw std::invalid_argument(path + ":" + std::to_string(t.LineOfRow(0)) +
                                ": column 't_s': expected the first sample at 0, got " + text::Number(time[0]));
  }
  demo.dt_s = time[1] - time[0];
  if (!(demo.dt_s > 0)) {
    throw std::invalid_argument(path + ":" + std::to_string(t.LineOfRow(1)) +
                                ": column 't_s': expected increasing times, got " + text::Number(time[1]) +
                                " after 0");
  }
  // A constant interval, to the precision of times printed with 9 significant digits.
  for (int k = 1; k < t.num_rows(); ++k) {
    if (std::abs(time[k] - k * demo.dt_s) > 1e-6 * demo.dt_s + 1e-12) {
      throw std::invalid_argument(path + ":" + std::to_string(t.LineOfRow(k)) +
                                  ": column 't_s': expected a constant interval, " + text::Number(k * demo.dt_s) +
                                  " s, got " + text::Number(time[k]) + " s");
    }
  }
  return demo;
}

std::string DemonstrationCsv(const kickstack::Demonstration& demo) {
  stats::CsvWriter csv;
  for (int k = 0; k < demo.num_samples(); ++k) {
    csv.Number("t_s", k * demo.dt_s);
    for (int i = 0; i < 3; ++i) csv.Number(kPosition[i], demo.position(k, i));
    if (demo.velocity.size() != 0) {
      for (int i = 0; i < 3; ++i) csv.Number(kVelocity[i], demo.velocity(k, i));
    }
    if (demo.acceleration.size() != 0) {
      for (int i = 0; i < 3; ++i) csv.Number(kAcceleration[i], demo.acceleration(k, i));
    }
    csv.EndRow();
  }
  return csv.str();
}

}  // namespace kickbench::engine
