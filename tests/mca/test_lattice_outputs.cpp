// The lattice in cermet-mca's outputs: the summary's "lattice" block against the packing's closed
// forms and a brute-force neighbour count, the sites a void removes against the map itself, and
// the snapshots' reference positions and ids against the site formula.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>
#include <set>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "../support/cli_runner.hpp"
#include "cermet/mca/lattice_report.hpp"
#include "mca_test_support.hpp"

namespace fs = std::filesystem;
using namespace cermet;
using namespace cermet::mca;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A W × H binder block with a circular void of radius R at (cx, cy).
struct Holed {
  scene::Specimen specimen;
  mixture::PhaseMap map;
  Model model;
};

Holed holed_block(double W, double H, double d, double cx, double cy, double R) {
  Holed h;
  h.specimen.width_m = W;
  h.specimen.height_m = H;
  // Pixels of √2·0.1 um, incommensurate with d: no site centre falls on a pixel edge, so which
  // pixel holds a site is not a matter of rounding.
  h.map = homogeneous_map(h.specimen, std::sqrt(2.0) * 0.1e-6, mixture::Phase::Binder, 0.0);
  for (int j = 0; j < h.map.ny; ++j)
    for (int i = 0; i < h.map.nx; ++i) {
      const double x = (i + 0.5) * h.map.pixel_size_m, y = (j + 0.5) * h.map.pixel_size_m;
      if (std::hypot(x - cx, y - cy) < R)
        h.map.phase[std::size_t(j) * h.map.nx + i] = std::uint8_t(mixture::Phase::Void);
    }
  ModelOptions o;
  o.automaton_size_m = d;
  h.model = build_model(h.map, test_support::law_of(test_support::nicr()), h.specimen, o);
  return h;
}

/// Pairs of automata at distance d (1e-6 d: rounding of the site formula only), by brute force
/// over all pairs — independent of the lattice's neighbour rule.
std::size_t neighbours_at_distance(const Model& m, double d) {
  const auto& a = m.automata;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j)
      n += std::abs(std::hypot(a.ref_x[j] - a.ref_x[i], a.ref_y[j] - a.ref_y[i]) - d) < 1e-6 * d;
  return n;
}

/// Closed forms of a full packing of `rows` rows, `columns` sites in the even rows and one fewer
/// in the odd rows (shifted by d/2, the last would stick out: W < (columns + 1)·d): sites, and
/// bonds = right neighbours in each row + two per site of each odd row to the row below/above.
std::pair<std::size_t, std::size_t> full_packing_counts(int rows, int columns) {
  const std::size_t even = std::size_t(rows + 1) / 2, odd = std::size_t(rows) / 2;
  const std::size_t sites = even * columns + odd * (columns - 1);
  const std::size_t bonds = even * (columns - 1) + odd * (columns - 2) +
                            std::size_t(rows - 1) * 2 * std::size_t(columns - 1);
  return {sites, bonds};
}

TEST(LatticeReport, FullBlockMatchesThePackingsClosedForms) {
  const double W = 6.1e-6, H = 4.0e-6, d = 0.3e-6;
  const Model m = test_support::block(W, H, d, test_support::law_of(test_support::nicr()),
                                      scene::PlaneModel::PlaneStress);
  const nlohmann::json l = lattice_report(m);
  // Rows of height √3/2·d and columns of width d that fit (mca-formulation.md §1): exact counts.
  const int rows = int(std::floor(H / (0.5 * std::sqrt(3.0) * d)));
  const int columns = int(std::floor(W / d));
  EXPECT_EQ(l["rows"], rows);
  EXPECT_EQ(l["columns_even_rows"], columns);
  EXPECT_EQ(l["columns_odd_rows"], columns - 1);
  // The packing is centred: origin at the margins' middle plus half a site (1e-9 um: rounding).
  EXPECT_NEAR(l["origin_um"][0].get<double>(), 1e6 * (0.5 * (W - columns * d) + 0.5 * d), 1e-9);
  EXPECT_NEAR(l["origin_um"][1].get<double>(),
              1e6 * (0.5 * (H - rows * 0.5 * std::sqrt(3.0) * d) + 0.25 * std::sqrt(3.0) * d),
              1e-9);
  const auto [sites, bonds] = full_packing_counts(rows, columns);
  EXPECT_EQ(l["sites"], sites);
  EXPECT_EQ(l["automata"], sites);
  EXPECT_EQ(l["sites_removed_by_void"], 0u);
  EXPECT_TRUE(l["removed_site_runs"].empty());
  EXPECT_EQ(l["bonds"], bonds);
  EXPECT_EQ(l["bonds"], neighbours_at_distance(m, d));
}

TEST(LatticeReport, AVoidRemovesExactlyTheSitesWhoseCentreIsInIt) {
  const double W = 8e-6, H = 6e-6, d = 0.25e-6, cx = 4.1e-6, cy = 2.9e-6, R = 1.5e-6;
  const Holed h = holed_block(W, H, d, cx, cy, R);
  const nlohmann::json l = lattice_report(h.model);
  const double x0 = l["origin_um"][0].get<double>() * 1e-6,
               y0 = l["origin_um"][1].get<double>() * 1e-6;
  const double rs = 0.5 * std::sqrt(3.0) * d;
  // The removed sites, from the reported runs, through the reported site formula.
  std::set<std::pair<int, int>> removed;
  for (const auto& run : l["removed_site_runs"])
    for (int c = run[1].get<int>(); c <= run[2].get<int>(); ++c) removed.insert({run[0], c});
  EXPECT_EQ(removed.size(), l["sites_removed_by_void"].get<std::size_t>());
  // Every site whose centre's pixel is void, and no other (the map decides, pixel for pixel).
  std::set<std::pair<int, int>> expected;
  const int rows = l["rows"], even = l["columns_even_rows"], odd = l["columns_odd_rows"];
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < ((r & 1) ? odd : even); ++c) {
      const double x = x0 + (c + 0.5 * (r & 1)) * d, y = y0 + r * rs;
      if (h.map.phase[h.map.index_at_point(x, y)] == std::uint8_t(mixture::Phase::Void))
        expected.insert({r, c});
    }
  EXPECT_EQ(removed, expected);
  EXPECT_EQ(l["sites"].get<std::size_t>(),
            l["automata"].get<std::size_t>() + l["sites_removed_by_void"].get<std::size_t>());
  // The hole's area in sites: πR²/Ω within one band of sites along its perimeter, 2πR·d/Ω
  // (a site is in or out by where its centre falls).
  const double omega = rs * d;
  EXPECT_NEAR(double(removed.size()), kPi * R * R / omega, 2 * kPi * R * d / omega);
  EXPECT_EQ(l["bonds"], neighbours_at_distance(h.model, d));
}

// --- the program's outputs ---------------------------------------------------------------------

std::vector<double> read_dataset(hid_t file, const std::string& path, std::vector<hsize_t>& dims) {
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(set, 0) << path;
  if (set < 0) return {};
  const hid_t space = H5Dget_space(set);
  dims.assign(std::size_t(H5Sget_simple_extent_ndims(space)), 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  std::size_t n = 1;
  for (hsize_t v : dims) n *= std::size_t(v);
  std::vector<double> data(n);
  H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Sclose(space);
  H5Dclose(set);
  return data;
}

TEST(LatticeOutputs, SummaryAndSnapshotsCarryTheLattice) {
  const fs::path out = test_cli::scratch("mca_lattice");
  const fs::path scene = fs::path(CERMET_TEST_DATA_DIR) / "scenes" / "patch_test.ini";
  const auto r = test_cli::run(fs::path(CERMET_BIN_DIR) / "cermet-mca",
                               "--scene " + scene.string() + " --out " + out.string(), "lattice");
  ASSERT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.back());
  const auto s = nlohmann::json::parse(test_cli::read_file(out / "summary.json"));
  const auto& l = s["lattice"];
  // patch_test.ini: 6 x 6 um, d = 0.3 um: 20 columns (19 in odd rows), floor(6 / 0.2598) = 23
  // rows, no void: 12·20 + 11·19 = 449 automata and 12·19 + 11·18 + 22·2·19 = 1262 bonds.
  EXPECT_EQ(l["columns_even_rows"], 20);
  EXPECT_EQ(l["rows"], 23);
  EXPECT_EQ(l["automata"], 449);
  EXPECT_EQ(l["bonds"], 1262);
  EXPECT_EQ(l["automata"], s["model"]["automata"]);
  EXPECT_EQ(l["bonds"], s["model"]["pairs"]);
  EXPECT_EQ(l["sites_removed_by_void"], 0);

  const hid_t file = H5Fopen((out / "snapshots.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  std::vector<hsize_t> dims;
  const auto ref = read_dataset(file, "/snapshot_0000/reference_position_m", dims);
  const std::size_t n = l["automata"];
  ASSERT_EQ(dims, (std::vector<hsize_t>{hsize_t(n), 3}));
  std::vector<hsize_t> id_dims;
  const auto ids = read_dataset(file, "/snapshot_0000/id", id_dims);
  ASSERT_EQ(ids.size(), n);
  // Ids row by row over the kept sites: id k sits at site k of the formula (no void here).
  const double d = l["automaton_size_um"].get<double>() * 1e-6;
  const double x0 = l["origin_um"][0].get<double>() * 1e-6,
               y0 = l["origin_um"][1].get<double>() * 1e-6;
  const int even = l["columns_even_rows"], odd = l["columns_odd_rows"];
  std::size_t k = 0;
  double worst = 0;
  for (int row = 0; row < l["rows"].get<int>(); ++row)
    for (int c = 0; c < ((row & 1) ? odd : even); ++c, ++k) {
      ASSERT_LT(k, n);
      EXPECT_EQ(ids[k], double(k));
      worst = std::max({worst, std::abs(ref[3 * k] - (x0 + (c + 0.5 * (row & 1)) * d)),
                        std::abs(ref[3 * k + 1] - (y0 + row * 0.5 * std::sqrt(3.0) * d)),
                        std::abs(ref[3 * k + 2])});
    }
  EXPECT_EQ(k, n);
  // The summary's origin is printed in um with 17 digits: 1e-9 d covers its rounding.
  EXPECT_LT(worst, 1e-9 * d);
  // The last snapshot keeps the same references (the lattice does not move with the automata).
  const int last = s["snapshots"].get<int>() - 1;
  char name[64];
  std::snprintf(name, sizeof name, "/snapshot_%04d/reference_position_m", last);
  EXPECT_EQ(read_dataset(file, name, dims), ref);
  H5Fclose(file);
  // ParaView sees both as point attributes.
  const std::string xdmf = test_cli::read_file(out / "snapshots.xdmf");
  EXPECT_NE(xdmf.find("Attribute Name=\"reference_position_m\""), std::string::npos);
  EXPECT_NE(xdmf.find("Attribute Name=\"id\""), std::string::npos);
}

}  // namespace
