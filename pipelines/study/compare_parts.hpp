#pragma once
// Two sweeps of the same points side by side (e.g. a study tier at two automaton sizes): per value
// of the varied key present in both and per metric, each sweep's mean with its 95 % interval and
// the ratio of the means with its log-delta interval (docs/theory/statistics.md §2). The ratio's
// interval decides: below or above 1 as a whole is a resolved change, straddling 1 is not
// resolved (never "no change": few seeds cannot show equality). Critical angles and energies of
// specimens that had not failed are lower bounds, as in the claims (paper-claims.md §2).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/claims.hpp"

namespace cermet::study {

/// The metrics a comparison reads when none are named.
const std::vector<std::string>& default_comparison_metrics();

/// Part `changed` against part `reference` of `parts` over the values of `key` that both have.
nlohmann::json compare_parts(const Parts& parts, const std::string& reference,
                             const std::string& changed, const std::string& key,
                             const std::vector<std::string>& metrics);

/// The comparison as a Markdown table (one row per point and metric).
std::string comparison_markdown(const nlohmann::json& comparison);

}  // namespace cermet::study
