// A phase map from a segmented grey-scale micrograph: Netpbm (PGM P2/P5, PPM P3/P6) read here,
// PNG through libpng's simplified API; grey levels mapped to phases by the nearest listed level.
#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "cermet/io/errors.hpp"
#include "cermet/mixture/nearest_particle.hpp"
#include "cermet/mixture/phase_map_io.hpp"

namespace cermet::mixture {

namespace {

constexpr const char* kImageFormats = "PGM (P2/P5), PPM (P3/P6) or PNG";

/// An image as 8-bit grey levels, row 0 at the top.
struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> grey;
};

[[noreturn]] void bad_image(const std::string& file, const std::string& what) {
  throw io::InputError(io::input_message(file, "import.image", what, kImageFormats));
}

/// The image's size from its header, before any pixel is allocated (64-bit product: a PNG header
/// may say 10^6 x 10^6).
void check_pixel_count(const std::string& file, std::uint64_t width, std::uint64_t height) {
  if (width * height > kMaxMapPixels)
    bad_image(file, "image of " + std::to_string(width) + " x " + std::to_string(height) +
                        " pixels is over the limit of " + std::to_string(kMaxMapPixels) +
                        " pixels");
}

/// Rec. 601 luma, the usual grey of a colour image.
std::uint8_t luma(double r, double g, double b) {
  return std::uint8_t(std::clamp(std::lround(0.299 * r + 0.587 * g + 0.114 * b), 0L, 255L));
}

/// Reads the next header token of a Netpbm file, skipping white space and # comments.
bool netpbm_token(std::istream& in, std::string& token) {
  token.clear();
  int c;
  while ((c = in.get()) != EOF) {
    if (c == '#') {
      while ((c = in.get()) != EOF && c != '\n') {
      }
    } else if (!std::isspace(c)) {
      token.push_back(char(c));
      break;
    }
  }
  while ((c = in.peek()) != EOF && !std::isspace(c) && c != '#') token.push_back(char(in.get()));
  return !token.empty();
}

long netpbm_number(std::istream& in, const std::string& file, const char* what, long lo, long hi) {
  std::string t;
  if (!netpbm_token(in, t)) bad_image(file, std::string("truncated header (") + what + ")");
  char* end = nullptr;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (end != t.c_str() + t.size() || v < lo || v > hi)
    bad_image(file, std::string("bad ") + what + " '" + t + "'");
  return v;
}

GreyImage read_netpbm(std::istream& in, const std::string& file) {
  std::string magic;
  netpbm_token(in, magic);
  const bool ascii = magic == "P2" || magic == "P3";
  const bool colour = magic == "P3" || magic == "P6";
  if (!(ascii || magic == "P5" || magic == "P6")) bad_image(file, "not a PGM/PPM file");
  GreyImage img;
  img.width = int(netpbm_number(in, file, "width", 1, 1 << 16));
  img.height = int(netpbm_number(in, file, "height", 1, 1 << 16));
  const long maxval = netpbm_number(in, file, "maxval", 1, 65535);
  check_pixel_count(file, std::uint64_t(img.width), std::uint64_t(img.height));
  const int channels = colour ? 3 : 1;
  const std::size_t samples = std::size_t(img.width) * img.height * channels;
  std::vector<double> v(samples);
  if (ascii) {
    for (std::size_t k = 0; k < samples; ++k)
      v[k] = double(netpbm_number(in, file, "sample", 0, maxval));
  } else {
    in.get();  // the single white-space byte after maxval
    const int bytes = maxval > 255 ? 2 : 1;
    std::vector<unsigned char> raw(samples * bytes);
    if (!in.read(reinterpret_cast<char*>(raw.data()), std::streamsize(raw.size())))
      bad_image(file, "truncated pixel data");
    for (std::size_t k = 0; k < samples; ++k)
      v[k] = bytes == 2 ? double((raw[2 * k] << 8) | raw[2 * k + 1]) : double(raw[k]);
  }
  const double to8 = 255.0 / double(maxval);
  img.grey.resize(std::size_t(img.width) * img.height);
  for (std::size_t p = 0; p < img.grey.size(); ++p)
    img.grey[p] = colour ? luma(v[3 * p] * to8, v[3 * p + 1] * to8, v[3 * p + 2] * to8)
                         : std::uint8_t(std::lround(v[p] * to8));
  return img;
}

GreyImage read_png(const std::string& file) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, file.c_str()))
    bad_image(file, std::string("unreadable PNG: ") + image.message);
  // Grey output: libpng converts colour to grey and removes any alpha channel itself.
  image.format = PNG_FORMAT_GRAY;
  // PNG dimensions go up to 2^31 - 1 each; PNG_IMAGE_SIZE is 32-bit arithmetic and wraps.
  if (std::uint64_t(image.width) * image.height > kMaxMapPixels) {
    png_image_free(&image);
    check_pixel_count(file, image.width, image.height);
  }
  GreyImage img;
  img.width = int(image.width);
  img.height = int(image.height);
  img.grey.resize(std::size_t(image.width) * image.height);  // one byte a grey pixel
  if (!png_image_finish_read(&image, nullptr, img.grey.data(), 0, nullptr)) {
    const std::string msg = image.message;
    png_image_free(&image);
    bad_image(file, "unreadable PNG: " + msg);
  }
  return img;
}

GreyImage read_grey_image(const std::filesystem::path& path) {
  const std::string file = path.string();
  // A device or pipe would be read forever (/dev/zero), a directory as an empty image.
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) bad_image(file, "does not exist");
  if (!std::filesystem::is_regular_file(st))
    bad_image(file, "is not a regular file (a directory, device or pipe)");
  std::ifstream in(path, std::ios::binary);
  if (!in) bad_image(file, "cannot read the image");
  unsigned char sig[8] = {};
  in.read(reinterpret_cast<char*>(sig), 8);
  if (in.gcount() == 8 && png_sig_cmp(sig, 0, 8) == 0) return read_png(file);
  in.clear();
  in.seekg(0);
  return read_netpbm(in, file);
}

/// Nearest listed level for each grey value 0–255 (ties to the darker level).
std::vector<Phase> grey_lookup(const GreyLevelMapping& mapping, const std::string& file) {
  if (mapping.levels.empty()) bad_image(file, "the grey-level mapping is empty");
  std::vector<Phase> lut(256);
  for (int g = 0; g < 256; ++g) {
    int best = 1 << 30;
    for (const auto& [level, phase] : mapping.levels)
      if (std::abs(level - g) < best) best = std::abs(level - g), lut[g] = phase;
  }
  return lut;
}

/// Grey level listed for `phase`, or −1.
int level_of(const GreyLevelMapping& mapping, Phase phase) {
  for (const auto& [level, p] : mapping.levels)
    if (p == phase) return level;
  return -1;
}

/// Labels 4-connected TiC regions 0, 1, … in raster order (iterative flood fill).
void label_particles(PhaseMap& map) {
  std::int32_t next = 0;
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < map.size(); ++start) {
    if (map.phase[start] != std::uint8_t(Phase::TiC) || map.particle_id[start] >= 0) continue;
    map.particle_id[start] = next;
    stack.push_back(start);
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      const int ix = int(k % map.nx), iy = int(k / map.nx);
      const int nbr[4][2] = {{ix - 1, iy}, {ix + 1, iy}, {ix, iy - 1}, {ix, iy + 1}};
      for (const auto& q : nbr) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= map.nx || q[1] >= map.ny) continue;
        const std::size_t j = map.index(q[0], q[1]);
        if (map.phase[j] == std::uint8_t(Phase::TiC) && map.particle_id[j] < 0) {
          map.particle_id[j] = next;
          stack.push_back(j);
        }
      }
    }
    ++next;
  }
}

}  // namespace

PhaseMap import_grey_image(const std::filesystem::path& file, double pixel_size_m,
                           const GreyLevelMapping& mapping) {
  if (!(pixel_size_m > 0))
    throw io::InputError(
        io::input_message(file.string(), "structure.pixel_um", "not positive", "> 0"));
  const GreyImage img = read_grey_image(file);
  const std::vector<Phase> lut = grey_lookup(mapping, file.string());
  const int tic_level = level_of(mapping, Phase::TiC);
  const int binder_level = level_of(mapping, Phase::Binder);
  PhaseMap map(img.width, img.height, pixel_size_m);
  for (int r = 0; r < img.height; ++r) {
    const int iy = mapping.top_row_first ? img.height - 1 - r : r;
    for (int ix = 0; ix < img.width; ++ix) {
      const std::uint8_t g = img.grey[std::size_t(r) * img.width + ix];
      const Phase phase = lut[g];
      const std::size_t k = map.index(ix, iy);
      map.phase[k] = std::uint8_t(phase);
      if (phase == Phase::TiC || phase == Phase::TiCSecondary) {
        map.tic_fraction[k] = 1.0f;
      } else if (phase == Phase::Transition) {
        // The grey level between the binder and TiC levels carries c, as in the paper's Fig. 4.
        const double c = tic_level >= 0 && binder_level >= 0 && tic_level != binder_level
                             ? double(binder_level - g) / double(binder_level - tic_level)
                             : 0.5;
        map.tic_fraction[k] = float(std::clamp(c, 0.0, 1.0));
      }
    }
  }
  label_particles(map);
  // Secondary and transition pixels belong to the nearest mesoparticle (as in generated maps).
  const NearestParticleField near = nearest_particle_field(map, /*periodic=*/false);
  for (std::size_t k = 0; k < map.size(); ++k) {
    const Phase p = Phase(map.phase[k]);
    if (p == Phase::TiCSecondary || p == Phase::Transition) map.particle_id[k] = near.nearest_id[k];
  }
  map.generator = {{"source", "import"}, {"image", file.string()}};
  return map;
}

GreyLevelMapping parse_grey_mapping(const std::string& text, const std::string& origin,
                                    const std::string& key) {
  constexpr const char* kAccepted =
      "level:phase pairs such as 0:tic,200:binder,255:void with levels 0-255 and phases binder, "
      "tic, tic_secondary, transition, void";
  GreyLevelMapping mapping;
  mapping.levels.clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(
        std::remove_if(item.begin(), item.end(), [](unsigned char c) { return std::isspace(c); }),
        item.end());
    if (item.empty()) continue;
    const auto colon = item.find(':');
    const auto bad = [&](const std::string& what) {
      throw io::InputError(io::input_message(origin, key, what, kAccepted));
    };
    if (colon == std::string::npos) bad("'" + item + "' is not level:phase");
    char* end = nullptr;
    const std::string level_text = item.substr(0, colon);
    const long level = std::strtol(level_text.c_str(), &end, 10);
    if (level_text.empty() || *end != '\0' || level < 0 || level > 255)
      bad("grey level '" + level_text + "' is not in 0-255");
    const std::string name = item.substr(colon + 1);
    bool known = false;
    for (int p = 0; p < kPhaseCount; ++p)
      if (name == to_string(Phase(p))) {
        if (mapping.levels.count(int(level))) bad("grey level " + level_text + " is listed twice");
        mapping.levels[int(level)] = Phase(p);
        known = true;
      }
    if (!known) bad("unknown phase '" + name + "'");
  }
  if (mapping.levels.empty())
    throw io::InputError(io::input_message(origin, key, "no grey levels given", kAccepted));
  return mapping;
}

}  // namespace cermet::mixture
