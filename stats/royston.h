// Royston's H test of multivariate normality (Royston 1983, Appl. Statist. 32:121-133;
// Royston 1992 normalisation), in the form of R's MVN >= 6 (`mvn(mvnTest = "royston")`),
// as specified in shared/reference/statistics.md. Used by the paper (Boeckmann & Laue,
// Sec. 6, Tables 3 and 4) on the 2-D ball rest positions: "normally distributed" if p >= 0.05.
//
// For data (n x p), 4 <= n <= 2000, p >= 2:
//  1. per column j: Pearson kurtosis k_j = n sum d^4 / (sum d^2)^2, d = x - mean;
//  2. W_j = Shapiro-Francia W' if k_j > 3, else Shapiro-Wilk W (AS R94) [variant kMvn];
//     Shapiro-Wilk W for every column [variant kShapiroWilkOnly, Royston's original test and
//     R's "sw-only"];
//  3. z_j = normalising transform of W_j (shapiro_wilk.h; for 4 <= n <= 11
//     z = (-log(g - log(1 - W)) - m)/s with g, m, log s polynomials in n, for n >= 12
//     z = (log(1 - W) - m)/s with m, log s polynomials in log n);
//  4. R_j = (Phi^-1(Phi(-z_j)/2))^2, computed without overflow (normal_distribution.h);
//  5. nu = 0.21364 + 0.015124 (log n)^2 - 0.0018034 (log n)^3, r_ij Pearson correlations,
//     c_ij = r_ij^5 (1 - 0.715 (1 - r_ij)^0.715 / nu), c_bar = sum_{i != j} c_ij / (p^2 - p),
//     e = p / (1 + (p - 1) c_bar)  (equivalent degrees of freedom);
//  6. H = e sum_j R_j / p,  p-value = P(chi^2_e > H) (upper tail computed directly).
// Unlike MVN <= 5.9 (and the CRAN package 'royston') the small-n branch is used for
// 4 <= n <= 11 only (their `n >= 4 || n <= 11` applied it to every n).
//
// Thread-safe, pure. All quantities dimensionless; data columns in any units.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace kickbench::stats {

enum class RoystonVariant {
  kMvn,              // Shapiro-Francia for leptokurtic columns (k > 3), else Shapiro-Wilk
  kShapiroWilkOnly,  // Shapiro-Wilk for every column
};

enum class UnivariateTest { kShapiroWilk, kShapiroFrancia };

// "mvn" / "sw-only" and "SW" / "SF": the names the command line and JSON use.
const char* ToString(RoystonVariant variant);
const char* ToString(UnivariateTest test);
// Parses "mvn" or "sw-only"; throws std::invalid_argument naming the value otherwise.
RoystonVariant ParseRoystonVariant(const std::string& text);

struct RoystonColumn {
  UnivariateTest test = UnivariateTest::kShapiroWilk;
  double kurtosis = 0.0;      // Pearson (non-excess) kurtosis k_j
  double w = 0.0;             // W_j of the test used
  double one_minus_w = 0.0;   // 1 - W_j without cancellation
  double z = 0.0;             // normalised W_j
  double chi_square = 0.0;    // R_j
};

struct RoystonResult {
  int n = 0;                          // number of observations (rows)
  int p = 0;                          // number of variables (columns)
  RoystonVariant variant = RoystonVariant::kMvn;
  std::vector<RoystonColumn> columns; // (p)
  Eigen::MatrixXd correlation;        // (p x p) Pearson correlation matrix
  double nu = 0.0;
  double c_bar = 0.0;                 // mean of c_ij over i != j
  double e = 0.0;                     // equivalent degrees of freedom
  double h = 0.0;                     // Royston's H, finite and >= 0
  double p_value = 1.0;               // P(chi^2_e > H), in [0, 1]; may underflow to 0

  // The paper's criterion: normally distributed when p_value >= alpha.
  bool IsNormal(double alpha = 0.05) const { return p_value >= alpha; }
};

struct RoystonOptions {
  RoystonVariant variant = RoystonVariant::kMvn;
  // Optional names of the p columns, used only in error messages ("column 'x2'").
  std::vector<std::string> column_names;
};

// Royston's H test of data (n x p). Preconditions (else std::invalid_argument with a
// one-line message naming the column or row): 4 <= n <= 2000, p >= 2, all values finite,
// no constant column, and (always true in practice) 1 + (p - 1) c_bar > 0.
RoystonResult RoystonTest(const Eigen::Ref<const Eigen::MatrixXd>& data,
                          const RoystonOptions& options = {});

}  // namespace kickbench::stats
