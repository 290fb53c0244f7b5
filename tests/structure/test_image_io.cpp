// Phase map pictures and the import of segmented grey-scale images (PGM/PPM/PNG).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cermet/io/errors.hpp"
#include "cermet/mixture/phase_map_io.hpp"

using namespace cermet::mixture;
namespace fs = std::filesystem;

namespace {

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("cermet_img_" + name);
}

/// A 6 × 4 test pattern, rows top to bottom as in the file:
///   row 0: TiC TiC binder binder void  binder
///   row 1: TiC TiC binder TiC    TiC   binder
///   rows 2–3: binder everywhere
const int kW = 6, kH = 4;
const int kGrey[kH][kW] = {{0, 0, 200, 200, 255, 200},
                           {0, 0, 200, 0, 0, 200},
                           {200, 200, 200, 200, 200, 200},
                           {200, 200, 200, 200, 200, 200}};

void expect_pattern(const PhaseMap& m) {
  ASSERT_EQ(m.nx, kW);
  ASSERT_EQ(m.ny, kH);
  for (int r = 0; r < kH; ++r)
    for (int c = 0; c < kW; ++c) {
      const Phase expected = kGrey[r][c] == 0     ? Phase::TiC
                             : kGrey[r][c] == 255 ? Phase::Void
                                                  : Phase::Binder;
      // The file's top row is the specimen's top row: iy = ny − 1 − r (exact).
      EXPECT_EQ(m.phase_at(c, kH - 1 - r), expected) << "row " << r << " column " << c;
    }
  // Two 4-connected TiC regions → two particles; c = 1 on TiC, 0 elsewhere (exact).
  const std::int32_t left = m.particle_id[m.index(0, 3)], right = m.particle_id[m.index(3, 2)];
  EXPECT_GE(left, 0);
  EXPECT_GE(right, 0);
  EXPECT_NE(left, right);
  EXPECT_EQ(m.particle_id[m.index(1, 2)], left);
  EXPECT_EQ(m.particle_id[m.index(4, 2)], right);
  EXPECT_EQ(m.tic_fraction[m.index(0, 3)], 1.0f);
  EXPECT_EQ(m.tic_fraction[m.index(2, 3)], 0.0f);
  EXPECT_DOUBLE_EQ(m.pixel_size_m, 0.2e-6);
}

}  // namespace

TEST(ImageImport, BinaryPgmImportsToTheExpectedPhases) {
  const fs::path f = temp("p5.pgm");
  {
    std::ofstream out(f, std::ios::binary);
    out << "P5\n# segmented micrograph\n" << kW << " " << kH << "\n255\n";
    for (const auto& row : kGrey)
      for (int g : row) out.put(char(g));
  }
  expect_pattern(import_grey_image(f, 0.2e-6, GreyLevelMapping{}));
}

TEST(ImageImport, AsciiPgmWithOtherMaxvalAndNearbyLevels) {
  // maxval 15 scales to 0–255; levels 1 and 13 (→ 17, 221) are nearest to 0 and 200.
  const fs::path f = temp("p2.pgm");
  {
    std::ofstream out(f);
    out << "P2 " << kW << " " << kH << " # comment after the size\n15\n";
    for (const auto& row : kGrey) {
      for (int g : row) out << (g == 0 ? 1 : g == 255 ? 15 : 13) << " ";
      out << "\n";
    }
  }
  expect_pattern(import_grey_image(f, 0.2e-6, GreyLevelMapping{}));
}

TEST(ImageImport, ColourPpmIsConvertedToGrey) {
  const fs::path f = temp("p6.ppm");
  {
    std::ofstream out(f, std::ios::binary);
    out << "P6\n" << kW << " " << kH << "\n255\n";
    for (const auto& row : kGrey)
      for (int g : row)
        for (int ch = 0; ch < 3; ++ch) out.put(char(g));  // grey in colour: luma = g
  }
  expect_pattern(import_grey_image(f, 0.2e-6, GreyLevelMapping{}));
}

TEST(ImageImport, PngPictureRoundTripsThroughTheImport) {
  // A map with every phase, written as a picture and read back: the map area of the picture (the
  // top rows, magnified ×10 to reach 640 px) maps back to the phases. Transition c = 0.5 and
  // nano-hardened binder have their own shades, so list them in the mapping.
  PhaseMap m(64, 8, 0.1e-6);
  for (int ix = 0; ix < 64; ++ix)
    for (int iy = 0; iy < 8; ++iy) {
      const std::size_t k = m.index(ix, iy);
      const int band = ix / 16;  // 0 TiC, 1 secondary, 2 transition, 3 binder; top-left pixel void
      m.phase[k] = std::uint8_t(band == 0   ? Phase::TiC
                                : band == 1 ? Phase::TiCSecondary
                                : band == 2 ? Phase::Transition
                                            : Phase::Binder);
      m.tic_fraction[k] = band == 2 ? 0.5f : band < 2 ? 1.0f : 0.0f;
      m.particle_id[k] = band < 3 ? 0 : -1;
    }
  m.phase[m.index(0, 7)] = std::uint8_t(Phase::Void);
  m.tic_fraction[m.index(0, 7)] = 0.0f;
  m.particle_id[m.index(0, 7)] = -1;
  const fs::path f = temp("map.png");
  write_phase_map_png(m, f);
  GreyLevelMapping mapping;
  mapping.levels = {{phase_map_grey(Phase::TiC, 1, 0), Phase::TiC},
                    {phase_map_grey(Phase::TiCSecondary, 1, 0), Phase::TiCSecondary},
                    {phase_map_grey(Phase::Transition, 0.5, 0), Phase::Transition},
                    {phase_map_grey(Phase::Binder, 0, 0), Phase::Binder},
                    {phase_map_grey(Phase::Void, 0, 0), Phase::Void}};
  const PhaseMap picture = import_grey_image(f, 0.01e-6, mapping);
  ASSERT_EQ(picture.nx, 640);  // 64 pixels × 10 (exact integer magnification)
  ASSERT_GT(picture.ny, 80);   // 8 rows × 10, plus the legend strip below
  const int strip = picture.ny - 80;
  for (int iy = 0; iy < 8; ++iy)
    for (int ix = 0; ix < 64; ++ix) {
      // Centre of the 10 × 10 block of map pixel (ix, iy), in picture coordinates (y up).
      const Phase got = picture.phase_at(ix * 10 + 5, strip + iy * 10 + 5);
      EXPECT_EQ(got, m.phase_at(ix, iy)) << "map pixel " << ix << ", " << iy;
    }
}

TEST(ImageImport, GreyShadesFollowTheRules) {
  // Transition darkens with c, nano darkens the binder, TiC is darkest, voids white (exact
  // 8-bit levels, strict order).
  EXPECT_LT(phase_map_grey(Phase::Transition, 0.9, 0), phase_map_grey(Phase::Transition, 0.1, 0));
  EXPECT_LT(phase_map_grey(Phase::Binder, 0, 0.5), phase_map_grey(Phase::Binder, 0, 0));
  EXPECT_LT(phase_map_grey(Phase::TiC, 1, 0), phase_map_grey(Phase::Transition, 1, 0));
  EXPECT_EQ(phase_map_grey(Phase::Void, 0, 0), 255);
}

TEST(ImageImport, MalformedImagesAreInputErrors) {
  EXPECT_THROW(import_grey_image(temp("missing.pgm"), 0.1e-6, {}), cermet::io::InputError);
  const fs::path f = temp("bad.pgm");
  std::ofstream(f) << "P7\n2 2\n255\n";
  EXPECT_THROW(import_grey_image(f, 0.1e-6, {}), cermet::io::InputError);
  std::ofstream(f, std::ios::binary) << "P5\n4 4\n255\nab";  // 2 of 16 bytes
  EXPECT_THROW(import_grey_image(f, 0.1e-6, {}), cermet::io::InputError);
  std::ofstream(f, std::ios::binary) << "\x89PNG\r\n\x1a\n garbage";
  EXPECT_THROW(import_grey_image(f, 0.1e-6, {}), cermet::io::InputError);
}

namespace {
/// A PNG file claiming width x height 8-bit grey pixels: signature, IHDR, an empty IDAT and IEND
/// (libpng reads the header up to the first IDAT). What a forged header looks like.
std::string png_header(std::uint32_t width, std::uint32_t height) {
  const auto be32 = [](std::uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  const auto chunk = [&](const std::string& type, const std::string& data) {
    // CRC-32 of the chunk type and data (the polynomial of the PNG specification).
    std::uint32_t crc = 0xFFFFFFFFu;
    for (const unsigned char b : type + data) {
      crc ^= b;
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return be32(std::uint32_t(data.size())) + type + data + be32(~crc);
  };
  return std::string("\x89PNG\r\n\x1a\n", 8) +
         chunk("IHDR", be32(width) + be32(height) + std::string("\x08\x00\x00\x00\x00", 5)) +
         chunk("IDAT", "") + chunk("IEND", "");
}
}  // namespace

TEST(ImageImport, AnOversizedImageIsRefusedFromItsHeader) {
  // 20000^2 (4e8 pixels) and 10^6^2 (1e12, whose 32-bit size wraps): refused with the limit
  // before any pixel buffer exists; before, the first allocated 400 MB and the second ~3.5 GB.
  for (const std::uint32_t side : {20000u, 1000000u}) {
    const fs::path f = temp("huge_" + std::to_string(side) + ".png");
    std::ofstream(f, std::ios::binary) << png_header(side, side);
    try {
      import_grey_image(f, 0.1e-6, {});
      ADD_FAILURE() << side << ": accepted";
    } catch (const cermet::io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("pixels is over the limit of 200000000"),
                std::string::npos)
          << e.what();
    }
  }
  // A device is not read (it was, forever, for /dev/zero).
  EXPECT_THROW(import_grey_image("/dev/zero", 0.1e-6, {}), cermet::io::InputError);
}

TEST(GreyMapping, ParsesAndRejects) {
  const GreyLevelMapping m = parse_grey_mapping("0:tic, 128:transition,220:binder", "t");
  ASSERT_EQ(m.levels.size(), 3u);
  EXPECT_EQ(m.levels.at(128), Phase::Transition);
  for (const char* bad : {"", "0:tic,0:binder", "300:tic", "x:tic", "0:steel", "0-tic"}) {
    try {
      parse_grey_mapping(bad, "scene.ini:3");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const cermet::io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("import.grey_levels"), std::string::npos) << e.what();
    }
  }
}
