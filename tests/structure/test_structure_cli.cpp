// cermet-structure end to end: a good run writes its three files; every invalid input ends with
// exit code 2, one line on stderr naming the key, and nothing in --out.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/mixture/area_fractions.hpp"
#include "cermet/mixture/phase_map_io.hpp"
#include "cermet/structure/generator.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kBin = fs::path(CERMET_BIN_DIR) / "cermet-structure";
const fs::path kData = CERMET_TEST_DATA_DIR;
/// Small specimen: the rules do not need the paper's 130 × 24 μm, and the suite stays fast.
const std::string kSmall = " --set specimen.width_um=30 --set specimen.height_um=12";

struct CliRun {
  int exit_code = -1;
  std::vector<std::string> stderr_lines;
  std::string stdout_text;
};

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("cermet_structure_cli_" + name);
  fs::remove_all(p);
  return p;
}

std::string read_file(const fs::path& f) {
  std::ifstream in(f);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

CliRun run(const std::string& args, const std::string& tag) {
  const fs::path err = scratch(tag + ".stderr"), out = scratch(tag + ".stdout");
  const std::string cmd =
      kBin.string() + " --quiet " + args + " > " + out.string() + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::istringstream lines(read_file(err));
  for (std::string line; std::getline(lines, line);) r.stderr_lines.push_back(line);
  r.stdout_text = read_file(out);
  return r;
}

/// A copy of a shipped material file with one line replaced.
fs::path material_with(const std::string& file, const std::string& key, const std::string& value) {
  std::istringstream in(read_file(kData / "materials" / file));
  std::ostringstream os;
  bool replaced = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + " ", 0) == 0 || line.rfind(key + "=", 0) == 0) {
      line = key + " = " + value;
      replaced = true;
    }
    os << line << "\n";
  }
  EXPECT_TRUE(replaced) << key;
  const fs::path f = scratch(file + "." + key + ".ini");
  std::ofstream(f) << os.str();
  return f;
}

bool empty_or_absent(const fs::path& dir) { return !fs::exists(dir) || fs::is_empty(dir); }

struct BadInput {
  std::string name, args, key;
  std::string accepted = "";  ///< also in the message when given (e.g. a choice key's values)
};

}  // namespace

TEST(StructureCli, WritesPhaseMapPictureAndSummary) {
  const fs::path out = scratch("good");
  const CliRun r = run(
      kSmall + " --set modified_layer.enabled=true --set interface.kind=wide --out " + out.string(),
      "good");
  ASSERT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.front());
  for (const char* f : {"phase_map.h5", "phase_map.png", "summary.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(s["status"], "complete");
  // ±0.01: the acceptance band for the achieved fraction.
  EXPECT_NEAR(s["results"]["tic_fraction"]["achieved"].get<double>(), 0.5, 0.01);
  EXPECT_GT(s["results"]["modified_layer"]["secondary_particles"].get<int>(), 0);
  EXPECT_GT(s["results"]["interface"]["transition_pixels"].get<int>(), 0);
  EXPECT_GT(s["wall_time_s"].get<double>(), 0.0);
  EXPECT_EQ(s["inputs"]["specimen"]["width_um"]["value"].get<double>(), 30.0);  // echoed exactly
  EXPECT_EQ(s["inputs"]["specimen"]["width_um"]["origin"], "--set");
  // The HDF5 map reads back (contract datasets) and is the map the summary describes: the same
  // pixels give the same fraction, bit for bit.
  const cermet::mixture::PhaseMap m = cermet::mixture::read_phase_map_hdf5(out / "phase_map.h5");
  EXPECT_EQ(m.nx, 300);  // 30 μm / 0.1 μm, exact
  EXPECT_EQ(m.ny, 120);
  EXPECT_EQ(m.seed, 1u);
  const cermet::mixture::AreaFractions f = cermet::mixture::area_fractions(m);
  const auto& reported = s["results"]["area_fractions"];
  EXPECT_EQ(f.pure_binder, reported["pure_binder"].get<double>());
  EXPECT_EQ(f.transition, reported["transition"].get<double>());
  EXPECT_EQ(f.tic_particles, reported["tic_particles"].get<double>());
  EXPECT_EQ(f.tic_equivalent, reported["tic_equivalent"].get<double>());
  // The default zone forms by dissolution: the TiC equivalent is the packed fraction (Σc is
  // conserved to ~1e-4 px per particle: 1e-6 of the area covers float summation over 36 000 px),
  // and the zone covers a large share of the area (a 0.8 um zone around 3 um particles at 50 %:
  // about half of it; 0.1 fails only if the zones went missing).
  EXPECT_EQ(s["results"]["interface"]["zone_placement"], "dissolution");
  EXPECT_EQ(s["inputs"]["interface"]["zone_placement"]["value"], "dissolution");  // the default
  // The depth conservation fixed is reported: about half the width for the linear profile (eq. (5)
  // of docs/theory/graded-zones.md: 0.52 w for the default particles; measured mean 0.516 here,
  // where the modified layer has thinned them). ±0.05 w covers the spread between particles and
  // fails if the depth were 0 (outward) or w (all inside).
  EXPECT_NEAR(
      s["results"]["interface"]["dissolution"]["zone_depth_over_width"]["mean"].get<double>(), 0.52,
      0.05);
  EXPECT_NEAR(f.tic_equivalent, s["results"]["tic_fraction"]["achieved"].get<double>(), 1e-6);
  EXPECT_GT(f.transition, 0.1);
  EXPECT_EQ(m.generator["inputs"]["structure"]["seed"]["value"], 1);
}

TEST(StructureCli, EachInvalidInputExitsTwoNamingTheKeyAndWritesNothing) {
  const fs::path table_bad = scratch("rising.csv");
  std::ofstream(table_bad) << "distance_um,ti_content\n0,48\n0.4,50\n0.8,0\n";
  const std::vector<BadInput> cases = {
      {"c above 1", "--set structure.tic_fraction=1.5", "structure.tic_fraction"},
      {"n above 1", "--set nano.content=1.2", "nano.content"},
      {"E not positive",
       "--set materials.binder=" + material_with("NiCr.ini", "E_GPa", "-5").string(),
       "material.E_GPa"},
      {"nu out of range",
       "--set materials.ceramic=" + material_with("TiC.ini", "poisson_ratio", "0.6").string(),
       "material.poisson_ratio"},
      {"E_t not below E",
       "--set materials.binder=" + material_with("NiCr.ini", "tangent_modulus_GPa", "250").string(),
       "material.tangent_modulus_GPa"},
      {"eps_u below yield strain",
       "--set materials.binder=" + material_with("NiCr.ini", "ultimate_strain", "0.001").string(),
       "material.ultimate_strain"},
      {"a below 1 (material)",
       "--set materials.ceramic=" + material_with("TiC.ini", "strength_ratio", "0.5").string(),
       "material.strength_ratio"},
      {"a below 1 (interface)", "--set interface.a_bound=0.5", "interface.a_bound"},
      {"unknown zone placement", "--set interface.kind=wide --set interface.zone_placement=inside",
       "interface.zone_placement", "one of outward, dissolution"},
      {"unreadable profile table",
       "--set interface.kind=wide --set interface.profile=table --set "
       "interface.profile_table=/nonexistent.csv",
       "interface.profile_table"},
      {"non-monotone profile table",
       "--set interface.kind=wide --set interface.profile=table --set interface.profile_table=" +
           table_bad.string(),
       "interface.profile_table"},
      {"unreachable fraction", "--set structure.tic_fraction=0.75", "structure.tic_fraction"},
      {"nano law breaks", "--set nano.content=1 --set nano.ultimate_strain_loss=1", "nano.content"},
      {"no room for secondaries",
       "--set modified_layer.enabled=true --set modified_layer.dissolved_fraction=0.9 "
       "--set modified_layer.deposit_distance_um=0.2",
       "modified_layer.deposit_distance_um"},
      {"gap below a pixel", "--set structure.min_gap_um=0.05", "structure.min_gap_um"},
      {"unknown key", "--set structure.tic_fracton=0.5", "structure.tic_fracton"},
      {"unreadable image", "--import /nonexistent.pgm", "import.image"},
      {"bad grey mapping", "--set import.grey_levels=0:steel", "import.grey_levels"},
  };
  for (const BadInput& c : cases) {
    const fs::path out = scratch("bad");
    const CliRun r = run(kSmall + " " + c.args + " --out " + out.string(), "bad");
    EXPECT_EQ(r.exit_code, 2) << c.name;
    ASSERT_EQ(r.stderr_lines.size(), 1u) << c.name;  // one line, exactly
    EXPECT_NE(r.stderr_lines[0].find(c.key), std::string::npos)
        << c.name << ": " << r.stderr_lines[0];
    EXPECT_NE(r.stderr_lines[0].find(c.accepted), std::string::npos)
        << c.name << ": " << r.stderr_lines[0];
    EXPECT_TRUE(empty_or_absent(out)) << c.name << ": output left in " << out;
  }
}

TEST(StructureCli, FailedRunLeavesAnEarlierCompleteRunUntouched) {
  const fs::path out = scratch("rerun");
  ASSERT_EQ(run(kSmall + " --out " + out.string(), "rerun").exit_code, 0);
  const std::string summary = read_file(out / "summary.json");
  EXPECT_EQ(
      run(kSmall + " --set structure.tic_fraction=0.75 --out " + out.string(), "rerun").exit_code,
      2);
  EXPECT_EQ(read_file(out / "summary.json"), summary);   // byte for byte
  for (const auto& entry : fs::directory_iterator(out))  // no staging folder left behind
    EXPECT_EQ(entry.path().filename().string().rfind(".staging", 0), std::string::npos);
}

TEST(StructureCli, ImportsASegmentedMicrograph) {
  const fs::path image = scratch("micrograph.pgm");
  {
    std::ofstream f(image, std::ios::binary);
    f << "P5\n100 60\n255\n";
    for (int r = 0; r < 60; ++r)
      for (int c = 0; c < 100; ++c) {
        const int dx = c % 50 - 25, dy = r % 30 - 15;
        f.put(char(dx * dx + dy * dy < 100 ? 0 : 200));  // a 2 × 2 grid of disks
      }
  }
  const fs::path out = scratch("import");
  const CliRun r = run(
      "--import " + image.string() + " --set interface.kind=wide --out " + out.string(), "import");
  ASSERT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.front());
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(s["results"]["particles"]["count"], 4);  // four disks, exact
  EXPECT_GT(s["results"]["interface"]["transition_pixels"].get<int>(), 0);
  EXPECT_EQ(s["source"], image.string());
}

TEST(StructureCli, ImportReportsTheImagesPhaseFractionsNotATarget) {
  // One disk of radius 12 px (grey 0, TiC) and a square hole of 10 x 10 px (grey 255, void under
  // the mapping below) in a binder field (grey 128) of 80 x 50 px; the test counts the pixels it
  // drew, so the fractions are known exactly.
  const fs::path image = scratch("two_phase.pgm");
  std::size_t tic = 0, hole = 0;
  {
    std::ofstream f(image, std::ios::binary);
    f << "P5\n80 50\n255\n";
    for (int r = 0; r < 50; ++r)
      for (int c = 0; c < 80; ++c) {
        const int dx = c - 25, dy = r - 25;
        const bool disk = dx * dx + dy * dy < 144, in_hole = c >= 60 && c < 70 && r >= 20 && r < 30;
        tic += disk;
        hole += in_hole;
        f.put(char(disk ? 0 : in_hole ? 255 : 128));
      }
  }
  const fs::path out = scratch("import_fractions"), err = scratch("import_fractions.stderr");
  // Not through run(), which adds --quiet: the console line is part of what is checked.
  const int status = std::system((kBin.string() + " --import " + image.string() +
                                  " --set import.grey_levels=0:tic,128:binder,255:void --out " +
                                  out.string() + " 2> " + err.string())
                                     .c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_file(err);
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
  const auto& f = s["results"]["phase_fractions"];
  const double all = 80.0 * 50.0;
  // Exact: pixel counts over 4000 pixels, the same division on both sides.
  EXPECT_DOUBLE_EQ(f["tic"].get<double>(), double(tic) / all);
  EXPECT_DOUBLE_EQ(f["void"].get<double>(), double(hole) / all);
  EXPECT_DOUBLE_EQ(f["binder"].get<double>(), double(4000 - tic - hole) / all);
  EXPECT_EQ(f["transition"].get<double>(), 0.0);
  // The particle fraction is over the solid pixels (void excluded), as for a packed map.
  EXPECT_DOUBLE_EQ(s["results"]["tic_fraction"]["achieved"].get<double>(),
                   double(tic) / double(4000 - hole));
  EXPECT_EQ(s["results"]["tic_fraction"]["source"], "imported");
  EXPECT_FALSE(s["results"]["tic_fraction"].contains("target"));
  // The console line says what the image holds, and names no target.
  std::string line;
  std::istringstream lines(read_file(err));
  for (std::string l; std::getline(lines, l);)
    if (l.rfind("cermet-structure: ", 0) == 0 && l.find("pixels") != std::string::npos) line = l;
  ASSERT_FALSE(line.empty()) << read_file(err);
  EXPECT_EQ(line.find("target"), std::string::npos) << line;
  char expected[64];
  std::snprintf(expected, sizeof expected, "imported: TiC %.4g", double(tic) / all);
  EXPECT_NE(line.find(expected), std::string::npos) << line << " / " << expected;
}

TEST(StructureCli, BenchReportsTheGenerationTime) {
  const CliRun r = run(kSmall + " --bench 2", "bench");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.stdout_text.find("generation wall time"), std::string::npos) << r.stdout_text;
}
