#pragma once
// Phase map files: HDF5 (the contract in docs/theory/file-contract.md §4), PNG pictures in the
// paper's style, and import from segmented grey-scale micrographs (PGM/PPM, PNG).
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "cermet/mixture/phase_map.hpp"

namespace cermet::mixture {

/// The largest map any reader accepts, checked from the file's header or dataspace before
/// anything is allocated: 2e8 pixels are 2.6 GB as a PhaseMap (13 bytes a pixel) and far more than
/// the scenes in data/scenes need.
inline constexpr std::uint64_t kMaxMapPixels = 200'000'000;

/// Datasets phase (uint8), tic_fraction, nano_fraction (float32), particle_id (int32), each of
/// shape (ny, nx), row 0 at y = 0; attributes pixel_size_m, width_m, height_m, seed,
/// row_order = "bottom_to_top", generator (JSON text of the generator parameters).
void write_phase_map_hdf5(const PhaseMap& map, const std::filesystem::path& file);
/// Throws io::OutputError if the file cannot be written (a full disk, no permission).
/// Throws io::InputError for a missing file, dataset or attribute, inconsistent shapes or a map of
/// more than kMaxMapPixels pixels.
PhaseMap read_phase_map_hdf5(const std::filesystem::path& file);

/// Picture in the paper's style (Figs. 2–4): binder light grey, TiC black, secondary TiC dark
/// grey-black, transition zone in shades by c, nano-hardened binder darker, voids white; a scale
/// bar and a legend strip below the map (8-bit grey PNG; the map occupies the top rows, y up).
/// Maps wider than `max_width_px` are box-averaged by an integer factor; maps narrower than
/// 640 px are magnified by an integer factor so that the legend stays readable.
void write_phase_map_png(const PhaseMap& map, const std::filesystem::path& file,
                         int max_width_px = 2600);

/// Grey level (0–255) of a map pixel in the picture: phase, c and n decide it. Exposed so that a
/// picture can be checked pixel by pixel and an imported micrograph can be mapped back.
std::uint8_t phase_map_grey(Phase phase, double tic_fraction, double nano_fraction);

/// Mapping of grey levels (0–255) of a segmented image to phases: the nearest listed level wins
/// (a tie goes to the darker level).
struct GreyLevelMapping {
  std::map<int, Phase> levels{{0, Phase::TiC}, {200, Phase::Binder}, {255, Phase::Void}};
  bool top_row_first = true;  ///< image rows go top to bottom (true for PGM/PPM/PNG files)
};

/// Reads binary or ASCII PGM (P2/P5) or PPM (P3/P6, converted to grey by Rec. 601 luma), or PNG
/// (any colour type, through libpng), and maps grey levels to phases. TiC and secondary TiC get
/// c = 1; transition pixels get c by their grey level between the binder and TiC levels (0.5 when
/// the mapping lacks one of them). Each 4-connected TiC region becomes a particle (ids 0, 1, … in
/// raster order from the bottom row); secondary and transition pixels take the id of the nearest
/// particle, as generated maps do. Throws io::InputError for an unreadable or malformed image.
PhaseMap import_grey_image(const std::filesystem::path& file, double pixel_size_m,
                           const GreyLevelMapping& mapping);

/// Parses "0:tic,200:binder,255:void" into a mapping (phase names as to_string gives them).
/// Errors name `origin` (where the text came from) and `key`.
GreyLevelMapping parse_grey_mapping(const std::string& text, const std::string& origin,
                                    const std::string& key = "import.grey_levels");

}  // namespace cermet::mixture
