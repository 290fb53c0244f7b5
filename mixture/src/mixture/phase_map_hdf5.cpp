// Phase map <-> HDF5 (contract in docs/theory/file-contract.md §4), through the checked layer
// (cermet/io/hdf5_file.hpp).
#include <algorithm>
#include <string>

#include "cermet/io/errors.hpp"
#include "cermet/io/hdf5_file.hpp"
#include "cermet/mixture/phase_map_io.hpp"

namespace cermet::mixture {

namespace {

/// The generator's parameters are a few hundred bytes of JSON; 1 MB bounds a forged attribute.
constexpr std::uint64_t kMaxGeneratorBytes = 1u << 20;

/// Reads the (ny, nx) dataset `name`; the first dataset read fixes the shape, the others must
/// match it. The pixel limit is checked from the dataspace, before anything is allocated.
template <class T>
std::vector<T> read_map_dataset(const io::h5::Reader& in, const char* name, int& nx, int& ny) {
  const std::vector<std::uint64_t> dims = in.shape(name);
  if (dims.size() != 2) in.fail(name, "dataset is not 2D");
  if (io::h5::element_count(dims) > kMaxMapPixels)
    in.fail(name, "map of " + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) +
                      " pixels is over the limit of " + std::to_string(kMaxMapPixels) + " pixels");
  // Both dimensions are now at most kMaxMapPixels, which fits an int.
  if (nx < 0) {
    ny = int(dims[0]);
    nx = int(dims[1]);
  } else if (dims[0] != std::uint64_t(ny) || dims[1] != std::uint64_t(nx)) {
    in.fail(name, "shape differs from the phase dataset");
  }
  return in.read<T>(name, kMaxMapPixels);
}

}  // namespace

void write_phase_map_hdf5(const PhaseMap& map, const std::filesystem::path& file) {
  io::h5::Writer out(file);
  const std::vector<std::uint64_t> dims = {std::uint64_t(map.ny), std::uint64_t(map.nx)};
  using io::h5::Storage;
  out.write("phase", map.phase, dims, Storage::ChunkedDeflate);
  out.write("tic_fraction", map.tic_fraction, dims, Storage::ChunkedDeflate);
  out.write("nano_fraction", map.nano_fraction, dims, Storage::ChunkedDeflate);
  out.write("particle_id", map.particle_id, dims, Storage::ChunkedDeflate);
  out.attribute("/", "pixel_size_m", map.pixel_size_m);
  out.attribute("/", "width_m", map.width_m());
  out.attribute("/", "height_m", map.height_m());
  out.attribute("/", "seed", std::uint64_t(map.seed));
  out.attribute("/", "row_order", std::string("bottom_to_top"));
  out.attribute("/", "phase_codes",
                std::string("0 binder, 1 tic, 2 tic_secondary, 3 transition, 4 void"));
  out.attribute("/", "generator", map.generator.dump());
  out.close();
}

PhaseMap read_phase_map_hdf5(const std::filesystem::path& file) {
  const io::h5::Reader in(file, "a phase map written by cermet-structure");
  PhaseMap m;
  m.nx = m.ny = -1;
  m.phase = read_map_dataset<std::uint8_t>(in, "phase", m.nx, m.ny);
  m.tic_fraction = read_map_dataset<float>(in, "tic_fraction", m.nx, m.ny);
  m.nano_fraction = read_map_dataset<float>(in, "nano_fraction", m.nx, m.ny);
  m.particle_id = read_map_dataset<std::int32_t>(in, "particle_id", m.nx, m.ny);
  m.pixel_size_m = in.attribute_double("pixel_size_m");
  if (in.has_attribute("seed")) m.seed = in.attribute_u64("seed");
  if (in.has_attribute("generator")) {
    const std::string gen = in.attribute_string("generator", kMaxGeneratorBytes);
    // Carried into every summary.json that reads the map: it must stay JSON.
    if (!gen.empty()) {
      m.generator = nlohmann::json::parse(gen, nullptr, false);
      if (m.generator.is_discarded()) in.fail("generator", "attribute is not valid JSON");
    }
  }
  m.validate(file.string());
  return m;
}

}  // namespace cermet::mixture
