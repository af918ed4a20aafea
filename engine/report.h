// What `kickbench run` writes about a finished suite besides the trials: the Welch
// comparisons and table.md (our rows beside the reference values, with the reference's own
// inconsistencies flagged, and the rest-position figures).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/suite.h"

namespace kickbench::engine {

// The per-kick values a comparison needs, of one condition.
struct ConditionSamples {
  Eigen::VectorXd distance_m;
  Eigen::VectorXd angle_deg;  // unsigned
};

// One-sided Welch test of `cmp` (stats/welch.h): {less, greater, metric, mean_less,
// mean_greater, t, df, p_value, alpha, significant}.
nlohmann::json RunComparison(const SuiteComparison& cmp, const ConditionSamples& less,
                             const ConditionSamples& greater);

// table.md of the suite; `summaries` in the order of suite.conditions (SummarizeCondition's
// objects), image links relative to the suite's directory.
std::string SuiteTableMarkdown(const Suite& suite, const std::vector<nlohmann::json>& summaries,
                               const std::vector<nlohmann::json>& comparisons);

}  // namespace kickbench::engine
