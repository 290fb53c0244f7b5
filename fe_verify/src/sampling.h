#pragma once
// deal.II-free pieces of the post-processing: sample records, point lists (CSV), the regular
// grid and its samples as the interface-gradient operator's field, statistics and the CSV / HDF5
// writers. The comparison stage resamples both solvers onto one grid from these files.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/fe/material_point.hpp"
#include "cermet/mixture/phase_map.hpp"

namespace cermet::mixture {
struct GridField;  // cermet/mixture/interface_gradient.hpp
}

namespace cermet::fe {

using Point2 = std::array<double, 2>;

/// The FE fields at one point.
struct FieldSample {
  Point2 x_m{};
  bool found = false;
  Mandel4 stress{};
  double sigma_int_Pa = 0;
  Point2 grad_sigma_int_Pa_per_m{};
  double eq_plastic_strain = 0;
  Point2 displacement_m{};
};

/// σ_int and its gradient from a stress and its gradient (Mandel, per coordinate direction):
/// ∇σ_int = 3/(2σ_int) · s : ∇σ.
void complete_intensity(FieldSample& s, const std::array<Mandel4, 2>& stress_gradient);

/// Reads points from a CSV with a header naming columns x_um and y_um (other columns ignored);
/// throws io::InputError naming the file and line.
std::vector<Point2> read_points_csv(const std::filesystem::path& file);

struct RegularGrid {
  double x0_m = 0, y0_m = 0, spacing_m = 0;
  int nx = 0, ny = 0;
  std::vector<Point2> points() const;  ///< cell-centred, x fastest, row 0 at the bottom
};
RegularGrid regular_grid(const std::array<double, 4>& domain_m, double spacing_m);

/// σ_int of the grid samples (Pa; NaN where a point was not found) as the interface-gradient
/// operator's field, with the given resolution (docs/theory/interface-gradient.md §3).
mixture::GridField stress_intensity_field(const RegularGrid& grid,
                                          const std::vector<FieldSample>& samples,
                                          double resolution_m);

/// count, mean, median, p10, p90, max (empty → count 0).
nlohmann::json statistics(std::vector<double> values);

void write_samples_csv(const std::filesystem::path& file, const std::vector<FieldSample>& samples);
/// Where a sampled state sits on the scene's time axis (the bending angle in degrees for
/// bending, the macroscopic strain for the RVE), as the field files and the MCA's snapshots.
struct TimeLabel {
  std::string axis;
  double value = 0;
};

/// The grid samples as HDF5 in SI units: 2D datasets (ny, nx), row 0 at y0, the coordinates of
/// the samples (`x_m` (nx), `y_m` (ny)), origin and spacing; and beside it (same stem, .xdmf) an
/// XDMF file that shows it in ParaView as a rectilinear grid of point data at `time`.
void write_grid_hdf5(const std::filesystem::path& file, const RegularGrid& grid,
                     const std::vector<FieldSample>& samples, const TimeLabel& time);
nlohmann::json to_json(const FieldSample& s);

}  // namespace cermet::fe
