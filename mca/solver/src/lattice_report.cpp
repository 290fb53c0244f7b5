#include "cermet/mca/lattice_report.hpp"

#include <cmath>
#include <vector>

namespace cermet::mca {

nlohmann::json lattice_report(const Model& model) {
  const HexLattice& lat = model.lattice;
  const double d = lat.geometry.size_m, rs = lat.geometry.row_spacing_m();
  // Occupied sites from the reference positions (build_model puts automaton centres exactly on
  // the sites), so the report needs nothing the model does not keep.
  std::vector<char> occupied(std::size_t(lat.rows) * std::size_t(lat.columns), 0);
  const auto& a = model.automata;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const int r = int(std::lround((a.ref_y[i] - lat.y0_m) / rs));
    const int c = int(std::lround((a.ref_x[i] - lat.x0_m) / d - 0.5 * (r & 1)));
    if (r >= 0 && r < lat.rows && c >= 0 && c < lat.columns_in_row(r))
      occupied[std::size_t(r) * lat.columns + c] = 1;
  }
  std::size_t sites = 0, removed = 0;
  nlohmann::json runs = nlohmann::json::array();
  for (int r = 0; r < lat.rows; ++r) {
    const int n = lat.columns_in_row(r);
    sites += std::size_t(n);
    for (int c = 0; c < n;) {
      if (occupied[std::size_t(r) * lat.columns + c]) {
        ++c;
        continue;
      }
      const int first = c;
      while (c < n && !occupied[std::size_t(r) * lat.columns + c]) ++c;
      removed += std::size_t(c - first);
      runs.push_back({r, first, c - 1});
    }
  }
  return {{"kind", "hexagonal, rows along x, odd rows shifted by +d/2"},
          {"automaton_size_um", d * 1e6},
          {"origin_um", {lat.x0_m * 1e6, lat.y0_m * 1e6}},
          {"origin_is", "centre of the automaton at row 0, column 0"},
          {"spacing_um", {{"along_row", d * 1e6}, {"between_rows", rs * 1e6}}},
          {"odd_row_shift_um", 0.5 * d * 1e6},
          {"rows", lat.rows},
          {"columns_even_rows", lat.columns},
          {"columns_odd_rows", lat.odd_columns},
          {"site_position", "x = x0 + (column + 0.5*(row mod 2))*d, y = y0 + row*sqrt(3)/2*d"},
          {"sites", sites},
          {"automata", a.size()},
          {"bonds", model.pairs.size()},
          {"id_rule", "automata numbered row by row, column by column, over the sites kept"},
          {"sites_removed_by_void", removed},
          {"removed_site_runs", runs},
          {"removed_site_runs_are", "[row, first column, last column]"}};
}

}  // namespace cermet::mca
