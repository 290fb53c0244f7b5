// Writes the small phase maps and the point list of the cermet-fe CLI and MPI tests into DIR:
//   discs_130x24.h5  the 130 x 24 um specimen at 1 um pixels with eight TiC discs (r = 3 um)
//   disc_narrow.h5   a 4 x 4 um window (0.2 um pixels) with one TiC disc, r = 1 um, narrow
//   interface disc_wide.h5     the same disc with a 0.8 um linear transition zone (paper Fig. 4)
//   points.csv       automaton-centre-like points (hexagonal, 2 um) over the specimen
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cermet/fe/synthetic_maps.hpp"
#include "cermet/mixture/phase_map_io.hpp"

int main(int argc, char** argv) {
  using namespace cermet;
  if (argc != 2) {
    std::fprintf(stderr, "usage: fe_test_maps DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  std::vector<fe::Disc> discs;
  for (int k = 0; k < 8; ++k)
    discs.push_back({(10.0 + 15.5 * k) * 1e-6, (k % 2 ? 8.0 : 15.0) * 1e-6, 3e-6});
  mixture::write_phase_map_hdf5(fe::disc_map(130, 24, 1e-6, discs), dir / "discs_130x24.h5");
  const std::vector<fe::Disc> one = {{2e-6, 2e-6, 1e-6}};
  mixture::write_phase_map_hdf5(fe::disc_map(20, 20, 0.2e-6, one), dir / "disc_narrow.h5");
  mixture::write_phase_map_hdf5(fe::disc_map(20, 20, 0.2e-6, one, 0.8e-6), dir / "disc_wide.h5");
  std::ofstream points(dir / "points.csv");
  points << "id,x_um,y_um\n";
  int id = 0;
  for (int row = 0; row * 1.7320508 + 1.0 < 24.0; ++row)
    for (double x = 1.0 + (row % 2); x < 130.0; x += 2.0)
      points << id++ << ',' << x << ',' << 1.0 + row * 1.7320508 << '\n';
  return 0;
}
