#pragma once
// The lattice a model was built on, as a user needs it to compare with a continuum field without
// re-implementing the packing: origin, spacings, rows and columns, counts of sites, automata and
// bonds, the id rule, and which sites a void removed (docs/theory/file-contract.md §4).
#include <nlohmann/json.hpp>

#include "cermet/mca/model.hpp"

namespace cermet::mca {

/// The "lattice" block of cermet-mca's summary.json. Sites removed by void are given as runs
/// [row, first column, last column] (a pore removes whole stretches of a row).
nlohmann::json lattice_report(const Model& model);

}  // namespace cermet::mca
