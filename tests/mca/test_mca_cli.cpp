// cermet-mca end to end: the shipped scenes run and write their files; bad input ends with exit 2,
// one line naming the key and nothing in --out; numerical trouble ends with exit 3.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../support/cli_runner.hpp"

namespace fs = std::filesystem;
using namespace cermet::test_cli;

namespace {

const fs::path kBin = fs::path(CERMET_BIN_DIR) / "cermet-mca";
const fs::path kScenes = fs::path(CERMET_TEST_DATA_DIR) / "scenes";

nlohmann::json summary(const fs::path& out) {
  return nlohmann::json::parse(read_file(out / "summary.json"));
}

TEST(McaCli, PatchSceneWritesEveryOutput) {
  const fs::path out = scratch("mca_patch");
  const auto r = run(
      kBin, "--scene " + (kScenes / "patch_test.ini").string() + " --out " + out.string(), "patch");
  ASSERT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.back());
  for (const char* f : {"summary.json", "series.csv", "breaks.csv", "snapshots.h5",
                        "snapshots.xdmf", "scene.resolved.ini"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto s = summary(out);
  EXPECT_EQ(s["status"], "complete");
  // Boundary-driven patch test, 50 ns: interior within 1 % of Hooke's law (measured 0.5 %; the
  // rest is the dynamics of a finite-time load and shrinks with patch.duration_ns).
  EXPECT_LT(s["results"]["max_relative_deviation_interior"].get<double>(), 0.01);
  EXPECT_EQ(s["inputs"]["scene"]["kind"]["value"], "patch");
}

TEST(McaCli, TensionSceneFollowsTheBindersResponse) {
  const fs::path out = scratch("mca_tension");
  const auto r = run(kBin,
                     "--scene " + (kScenes / "uniaxial_tension.ini").string() +
                         " --set uniaxial.max_strain=0.006 --out " + out.string(),
                     "tension");
  ASSERT_EQ(r.exit_code, 0);
  const auto res = summary(out)["results"];
  // Apparent modulus from the elastic fit: E = 210 GPa within 3 % (ramped dynamic load).
  EXPECT_NEAR(res["apparent_modulus_GPa"].get<double>(), 210.0, 0.03 * 210.0);
  // Φ at ε = 0.006: 350 + 2000·(0.006 − 0.00167) = 358.7 MPa (grip stress, 2 %).
  EXPECT_NEAR(res["peak_stress_MPa"].get<double>(), 358.7, 0.02 * 358.7);
}

TEST(McaCli, BadUniaxialProgramsAreInputErrorsNamingTheKey) {
  // A repeated waypoint, a move shorter than its ramps (0.01 → 0.0099 at 1 m/s and 20 ns ramps
  // needs 1.4e-3), a value outside [-1, 1] and a word: each exits 2 with one line and no output.
  int k = 0;
  for (const char* program : {"0.01,0.01", "0.01,0.0099", "0.01,2", "0.01,unload"}) {
    const fs::path out = scratch("mca_program_" + std::to_string(k));
    const auto r = run(kBin,
                       "--scene " + (kScenes / "uniaxial_tension.ini").string() +
                           " --set uniaxial.program=" + program + " --out " + out.string(),
                       "program_" + std::to_string(k++));
    EXPECT_EQ(r.exit_code, 2) << program;
    ASSERT_EQ(r.stderr_lines.size(), 1u) << program;
    EXPECT_NE(r.stderr_lines[0].find("uniaxial.program"), std::string::npos) << r.stderr_lines[0];
    EXPECT_NE(r.stderr_lines[0].find("[-1, 1]"), std::string::npos) << r.stderr_lines[0];
    EXPECT_TRUE(empty_or_absent(out)) << program;
  }
}

TEST(McaCli, BadBendingProgramsAreInputErrorsNamingTheKey) {
  // A repeated waypoint, an angle outside [0, 90], a hold without unit, a word: exit 2, one line
  // naming bending.program and the range, nothing written.
  int k = 0;
  for (const char* program : {"2,2", "2,100", "2,hold 5", "2,unload"}) {
    const fs::path out = scratch("mca_bprogram_" + std::to_string(k));
    const auto r = run(kBin,
                       "--scene " + (kScenes / "three_point_bending.ini").string() +
                           " --set mca.automaton_size_um=1 --set \"bending.program=" + program +
                           "\" --out " + out.string(),
                       "bprogram_" + std::to_string(k++));
    EXPECT_EQ(r.exit_code, 2) << program;
    ASSERT_EQ(r.stderr_lines.size(), 1u) << program;
    EXPECT_NE(r.stderr_lines[0].find("bending.program"), std::string::npos) << r.stderr_lines[0];
    EXPECT_NE(r.stderr_lines[0].find("[0, 90]"), std::string::npos) << r.stderr_lines[0];
    EXPECT_TRUE(empty_or_absent(out)) << program;
  }
}

TEST(McaCli, UnknownKeyIsAnInputErrorAndWritesNothing) {
  const fs::path out = scratch("mca_badkey");
  const auto r = run(kBin,
                     "--scene " + (kScenes / "patch_test.ini").string() +
                         " --set mca.automaton_sise_um=0.3 --out " + out.string(),
                     "badkey");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.stderr_lines.size(), 1u);
  EXPECT_NE(r.stderr_lines[0].find("mca.automaton_sise_um"), std::string::npos);
  EXPECT_NE(r.stderr_lines[0].find("mca.automaton_size_um"), std::string::npos);  // the fix
  EXPECT_TRUE(empty_or_absent(out));
}

TEST(McaCli, OutOfRangeValueNamesTheRange) {
  const fs::path out = scratch("mca_range");
  const auto r = run(kBin,
                     "--scene " + (kScenes / "patch_test.ini").string() +
                         " --set mca.automaton_size_um=-1 --out " + out.string(),
                     "range");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.stderr_lines.size(), 1u);
  EXPECT_NE(r.stderr_lines[0].find("(0, 100]"), std::string::npos) << r.stderr_lines[0];
  EXPECT_TRUE(empty_or_absent(out));
}

TEST(McaCli, MissingPhaseMapFileIsAnInputError) {
  const fs::path out = scratch("mca_nomap");
  const auto r = run(kBin,
                     "--scene " + (kScenes / "three_point_bending.ini").string() +
                         " --set mca.phase_map=/nonexistent/map.h5 --out " + out.string(),
                     "nomap");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.stderr_lines.size(), 1u);
  EXPECT_NE(r.stderr_lines[0].find("/nonexistent/map.h5"), std::string::npos);
  EXPECT_TRUE(empty_or_absent(out));
}

TEST(McaCli, TimeStepAboveTheStabilityLimitIsAnInputError) {
  const fs::path out = scratch("mca_dt");
  // Five times the default safety factor 0.25: beyond the schema's range for any material.
  const auto r = run(kBin,
                     "--scene " + (kScenes / "patch_test.ini").string() +
                         " --set mca.time_step_safety=1.25 --out " + out.string(),
                     "dt");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.stderr_lines.size(), 1u);
  EXPECT_NE(r.stderr_lines[0].find("mca.time_step_safety"), std::string::npos);
  EXPECT_NE(r.stderr_lines[0].find("(0, 1]"), std::string::npos) << r.stderr_lines[0];
  EXPECT_TRUE(empty_or_absent(out));
}

TEST(McaCli, TimeStepAboveTheMaterialsSpinLimitIsAnInputError) {
  // The composite at d = 0.1 um with k = 0.64 blew up at step 46 (exit 3) while the schema said
  // "stable below 0.65": TiC's spin mode limits k to 0.602, of which a scene may use 0.9
  // (docs/theory/integration.md section 2). Now it is refused before the first step; 0.54 runs.
  const fs::path out = scratch("mca_dt_tic");
  const std::string scene = "--scene " + (kScenes / "three_point_bending.ini").string() +
                            " --set mca.automaton_size_um=0.1 --set output.snapshots=0"
                            " --set specimen.width_um=40 --set specimen.height_um=8"
                            " --set bending.span_um=36 --set bending.support_radius_um=3"
                            " --set bending.mandrel_radius_um=3";
  const auto r =
      run(kBin, scene + " --set mca.time_step_safety=0.64 --out " + out.string(), "dt_tic");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.stderr_lines.size(), 1u);
  EXPECT_NE(r.stderr_lines[0].find("mca.time_step_safety"), std::string::npos);
  EXPECT_NE(r.stderr_lines[0].find("(0, 0.5422]"), std::string::npos) << r.stderr_lines[0];
  EXPECT_TRUE(empty_or_absent(out));
  const fs::path ok = scratch("mca_dt_tic_ok");
  EXPECT_EQ(
      run(kBin,
          scene + " --set mca.time_step_safety=0.54 --set mca.max_steps=60 --out " + ok.string(),
          "dt_tic_ok")
          .exit_code,
      0);
}

TEST(McaCli, NearIncompressiblePlaneStrainIsAnInputError) {
  // Plane strain with nu = 0.49 or 0.499 blew up at every k tried (0.25 down to 0.02, at the same
  // simulated time: not a time-step instability) with a message blaming the time step. Now the
  // material is refused up front, naming its file, the key and the reason.
  const std::string nicr = read_file(fs::path(CERMET_TEST_DATA_DIR) / "materials" / "NiCr.ini");
  int k = 0;
  for (const char* nu : {"0.49", "0.499"}) {
    const fs::path dir = scratch("mca_nu_" + std::to_string(k));
    fs::create_directories(dir);
    std::string text = nicr;
    text.replace(text.find("poisson_ratio = 0.30"), 20, std::string("poisson_ratio = ") + nu);
    std::ofstream(dir / "binder.ini") << text;
    const fs::path out = dir / "out";
    const auto r = run(kBin,
                       "--scene " + (kScenes / "uniaxial_tension.ini").string() +
                           " --set specimen.plane=plane_strain --set materials.binder=" +
                           (dir / "binder.ini").string() + " --out " + out.string(),
                       "nu_" + std::to_string(k++));
    EXPECT_EQ(r.exit_code, 2) << nu;
    ASSERT_EQ(r.stderr_lines.size(), 1u) << nu;
    EXPECT_NE(r.stderr_lines[0].find("binder.ini: material.poisson_ratio"), std::string::npos)
        << r.stderr_lines[0];
    EXPECT_NE(r.stderr_lines[0].find("near-incompressible"), std::string::npos);
    EXPECT_TRUE(empty_or_absent(out)) << nu;
  }
}

TEST(McaCli, StepLoadRuns) {
  // uniaxial.ramp_time_ns = 0: the grips' kinetic energy is energy put in; before, the energy
  // guard stopped this at step 6 as a blow-up (exit 3).
  const fs::path out = scratch("mca_step");
  const auto r = run(kBin,
                     "--scene " + (kScenes / "uniaxial_tension.ini").string() +
                         " --set uniaxial.ramp_time_ns=0 --set uniaxial.max_strain=0.003 "
                         "--set output.snapshots=0 --out " +
                         out.string(),
                     "step");
  ASSERT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.back());
  EXPECT_EQ(summary(out)["status"], "complete");
}

// A small homogeneous beam on the shipped bending scene's fixture (docs/theory/load-points.md).
std::string small_bending(const std::string& extra) {
  return "--scene " + (kScenes / "three_point_bending.ini").string() +
         " --set mca.material=binder --set specimen.width_um=30 --set specimen.height_um=6"
         " --set bending.span_um=26 --set mca.automaton_size_um=0.5 --set "
         "bending.max_angle_deg=0.3 --set output.snapshots=0 " +
         extra;
}

TEST(McaCli, BendingReportsTheBeamAndTheLoadPoints) {
  const fs::path out = scratch("mca_bending_small");
  const auto r = run(kBin, small_bending("--out " + out.string()), "bending_small");
  ASSERT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.back());
  const std::string series = read_file(out / "series.csv");
  const std::string header = series.substr(0, series.find('\n'));
  for (const char* c :
       {"deflection_um", "beam_deflection_um", "beam_bending_angle_deg",
        "plastic_near_mandrel_J_per_m", "plastic_near_supports_J_per_m", "plastic_span_J_per_m"})
    EXPECT_NE(header.find(c), std::string::npos) << c;
  const auto res = summary(out)["results"];
  EXPECT_EQ(res["load_contact"]["law"], "patch");
  // Beside the slope by mandrel travel, the beam's own (their physics: test_load_points.cpp).
  const auto& k = res["initial_stiffness_N_per_m_per_um"];
  EXPECT_GT(k["by_mandrel_travel"].get<double>(), 0.0);
  EXPECT_GT(k["by_beam_deflection"].get<double>(), 0.0);
  EXPECT_GT(res["initial_slope_by_beam_deflection_per_deg"].get<double>(), 0.0);
  // No bond broke (0.3 deg of a binder beam): no critical angle, and a reason instead.
  EXPECT_TRUE(res["critical_angle_deg"].is_null());
  EXPECT_FALSE(res["critical_angle_note"].get<std::string>().empty());
  for (const char* key : {"broken_bonds_by_cause", "ultimate_strain_failures", "plastic_work",
                          "interface_share_all_causes", "kinetic_to_external_work_at_peak"})
    EXPECT_TRUE(res.contains(key)) << key;
  EXPECT_TRUE(res["load_linearity"].is_null());  // the run did not reach 1 deg
}

TEST(McaCli, BendingProgramUnloadsHoldsAndReloads) {
  // Load to 0.6 deg, unload to 0.2, rest, reload to 0.8 (docs/theory/load-programs.md): the run
  // ends with the program, summary.json gives the waypoints' times and the hold, and series.csv
  // goes down to the unloading waypoint and up to the last.
  const fs::path out = scratch("mca_bprogram_run");
  const auto r = run(kBin,
                     small_bending("--set bending.max_angle_deg=5 --set bending.ramp_time_us=0.005 "
                                   "--set \"bending.program=0.6, 0.2, hold 0.05 us, 0.8\" --out " +
                                   out.string()),
                     "bprogram_run");
  ASSERT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.back());
  const auto s = summary(out);
  const auto& prog = s["results"]["program"];
  ASSERT_EQ(prog["waypoint_times_us"].size(), 3u);
  ASSERT_EQ(prog["holds_us"].size(), 1u);
  EXPECT_EQ(prog["bending_angle_waypoints_deg"][1].get<double>(), 0.2);
  // The hold lasts what it says (μs, round-off).
  EXPECT_NEAR(prog["holds_us"][0][1].get<double>() - prog["holds_us"][0][0].get<double>(), 0.05,
              1e-9);
  std::istringstream csv(read_file(out / "series.csv"));
  std::string line;
  std::getline(csv, line);
  int column = 0;
  for (std::size_t pos = 0; line.substr(pos, 18) != "bending_angle_deg,"; ++column)
    pos = line.find(',', pos) + 1;
  double first_max = 0, low_after = 1e9, last = 0;
  bool turned = false;
  while (std::getline(csv, line)) {
    std::istringstream cells(line);
    std::string cell;
    for (int c = 0; c <= column; ++c) std::getline(cells, cell, ',');
    const double alpha = std::stod(cell);
    if (!turned && alpha < first_max - 0.05) turned = true;
    if (!turned) first_max = std::max(first_max, alpha);
    if (turned) low_after = std::min(low_after, alpha);
    last = alpha;
  }
  // The waypoints are reached to the series' sampling: 400 rows over ~0.11 us at 4 m/s are
  // ~1.1 nm of mandrel travel apart, and 0.01 deg is 2.3 nm on this 26 um span.
  EXPECT_NEAR(first_max, 0.6, 0.01);
  EXPECT_NEAR(low_after, 0.2, 0.01);
  EXPECT_NEAR(last, 0.8, 0.01);
}

TEST(McaCli, LoadPatchKeysAreChecked) {
  const fs::path out = scratch("mca_patch_width");
  auto r = run(kBin, small_bending("--set bending.patch_half_width_um=0 --out " + out.string()),
               "patch_width");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.stderr_lines.size(), 1u);
  EXPECT_NE(r.stderr_lines[0].find("bending.patch_half_width_um"), std::string::npos);
  EXPECT_TRUE(empty_or_absent(out));
  // The patch is frictionless: friction needs one of the other contact laws.
  r = run(kBin, small_bending("--set bending.friction=0.2 --out " + out.string()),
          "patch_friction");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.stderr_lines.size(), 1u);
  EXPECT_NE(r.stderr_lines[0].find("bending.friction"), std::string::npos) << r.stderr_lines[0];
  EXPECT_TRUE(empty_or_absent(out));
}

TEST(McaCli, AFailedRunLeavesAnEarlierSummaryUntouchedOrAbsent) {
  // A complete run, then a failing run into the same folder: the folder must not end up with a
  // summary that describes a run that did not finish.
  const fs::path out = scratch("mca_rerun");
  ASSERT_EQ(run(kBin, "--scene " + (kScenes / "patch_test.ini").string() + " --out " + out.string(),
                "rerun1")
                .exit_code,
            0);
  const std::string before = read_file(out / "summary.json");
  // k = 0.63 passes the schema but not the binder's spin limit (0.627 accepted): the run is
  // refused after its output was staged, before the first step.
  EXPECT_EQ(run(kBin,
                "--scene " + (kScenes / "patch_test.ini").string() +
                    " --set mca.time_step_safety=0.63 --out " + out.string(),
                "rerun2")
                .exit_code,
            2);
  EXPECT_EQ(read_file(out / "summary.json"), before);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().rfind(".staging", 0), std::string::npos);
}

}  // namespace

namespace {

// Mass scaling (docs/theory/mass-scaling.md): a bad mode or target wave speed is an input error
// naming the key and what it accepts, and nothing is written.
TEST(McaCli, BadMassScalingIsAnInputErrorNamingKeyAndRange) {
  const struct {
    const char* set;
    const char* key;
    const char* accepted;
  } cases[] = {
      {"mca.mass_scaling=fast", "mca.mass_scaling", "stiff_phase"},
      {"mca.mass_scaling_wave_speed_m_per_s=0", "mca.mass_scaling_wave_speed_m_per_s",
       "(0, 100000] m/s"},
      {"mca.mass_scaling_wave_speed_m_per_s=-300", "mca.mass_scaling_wave_speed_m_per_s",
       "(0, 100000] m/s"},
      {"mca.mass_scaling_max_kinetic_ratio=0", "mca.mass_scaling_max_kinetic_ratio", "(0, 1]"}};
  int k = 0;
  for (const auto& c : cases) {
    const fs::path out = scratch("mca_mass_" + std::to_string(k));
    const auto r = run(kBin,
                       "--scene " + (kScenes / "patch_test.ini").string() + " --set " + c.set +
                           " --out " + out.string(),
                       "mass_" + std::to_string(k++));
    EXPECT_EQ(r.exit_code, 2) << c.set;
    ASSERT_EQ(r.stderr_lines.size(), 1u) << c.set;
    EXPECT_NE(r.stderr_lines[0].find(c.key), std::string::npos) << r.stderr_lines[0];
    EXPECT_NE(r.stderr_lines[0].find(c.accepted), std::string::npos) << r.stderr_lines[0];
    EXPECT_TRUE(empty_or_absent(out)) << c.set;
  }
}

}  // namespace

namespace {

// The kinetic guard of mass scaling (docs/theory/mass-scaling.md §4): above the threshold a
// scaled run warns in one stderr line and in summary.json, and still completes (a quality flag,
// not a failure); an unscaled run has no guard. A TiC beam scaled to the binder's sound speed
// reports the gain c_TiC/c* and the added mass s − 1 with s = (c_TiC/c*)².
TEST(McaCli, MassScaledBendingReportsTheScalingAndTheKineticGuard) {
  // c* = the NiCr sound speed of data/materials (5801.1935 m/s); TiC 10020.673 m/s.
  const double c_star = 5801.1935, c_tic = 10020.673;
  const std::string guard =
      " --set mca.mass_scaling_max_kinetic_ratio=1e-6 --set mca.material=ceramic";
  const fs::path out = scratch("mca_mass_guard");
  const auto r = run(kBin,
                     small_bending("--set mca.mass_scaling=stiff_phase "
                                   "--set mca.mass_scaling_wave_speed_m_per_s=5801.1935" +
                                   guard + " --out " + out.string()),
                     "mass_guard");
  ASSERT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.back());
  int warnings = 0;
  for (const auto& line : r.stderr_lines)
    warnings += line.find("warning: not quasi-static") != std::string::npos;
  EXPECT_EQ(warnings, 1);
  const auto s = summary(out);
  EXPECT_EQ(s["status"], "complete");
  ASSERT_EQ(s["warnings"].size(), 1u);
  EXPECT_TRUE(s["results"]["kinetic_to_external_work"]["guard"]["exceeded"].get<bool>());
  const auto& ms = s["performance"]["mass_scaling"];
  EXPECT_EQ(ms["mode"], "stiff_phase");
  // The key's 8 digits and the file's rounded speeds: 1e-6 relative.
  EXPECT_NEAR(ms["time_step_gain"].get<double>(), c_tic / c_star, 1e-6 * c_tic / c_star);
  const double s_factor = (c_tic / c_star) * (c_tic / c_star);
  EXPECT_NEAR(ms["added_mass_fraction"].get<double>(), s_factor - 1, 1e-6 * s_factor);
  const fs::path plain = scratch("mca_mass_guard_off");
  const auto r0 = run(kBin, small_bending(guard + " --out " + plain.string()), "mass_guard_off");
  ASSERT_EQ(r0.exit_code, 0);
  const auto s0 = summary(plain);
  EXPECT_TRUE(s0["warnings"].empty());
  EXPECT_FALSE(s0["results"]["kinetic_to_external_work"]["guard"]["active"].get<bool>());
  EXPECT_EQ(s0["performance"]["mass_scaling"]["time_step_gain"].get<double>(), 1.0);
}

}  // namespace

namespace {

/// A 120 × 60 pixel PGM of the 12 × 6 µm tension specimen at 0.1 µm pixels: TiC (grey 0) on the
/// left half, binder (grey 200) on the right — two layers in series along the pull.
fs::path write_two_layer_image(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path file = dir / "two_layers.pgm";
  std::ofstream out(file, std::ios::binary);
  out << "P5\n120 60\n255\n";
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 120; ++x) out.put(char(x < 60 ? 0 : 200));
  return file;
}

}  // namespace

TEST(McaCli, ImportImageIsTheStructureTheRunSimulates) {
  // import.image is read by cermet-mca itself (as by cermet-structure): the run's summary names
  // the image, its structure report has the image's TiC half, and the bar is as stiff as two
  // layers in series, E = 1/(0.5/E_TiC + 0.5/E_NiCr) = 286.4 GPa (E_TiC = 450, E_NiCr = 210).
  // 5 %: the tension scene's 3 % of a ramped dynamic load, plus the interface's local constraint
  // of the two Poisson ratios (0.19, 0.30), which the series bound ignores.
  const fs::path dir = scratch("mca_import");
  const fs::path image = write_two_layer_image(dir / "in");
  const fs::path out = dir / "run";
  const auto r = run(kBin,
                     "--scene " + (kScenes / "uniaxial_tension.ini").string() +
                         " --set mca.material=map --set import.image=" + image.string() +
                         " --set uniaxial.max_strain=0.001 --out " + out.string(),
                     "import");
  ASSERT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.back());
  const auto s = summary(out);
  EXPECT_EQ(s["phase_map"]["source"], image.string());
  EXPECT_NEAR(s["phase_map"]["structure"]["tic_fraction"]["achieved"].get<double>(), 0.5, 1e-9);
  const double E = s["results"]["apparent_modulus_GPa"].get<double>();
  EXPECT_NEAR(E, 286.4, 0.05 * 286.4);
}

TEST(McaCli, ImportImageWithAPhaseMapIsAnInputError) {
  const fs::path dir = scratch("mca_import_twice");
  const fs::path image = write_two_layer_image(dir / "in");
  const fs::path out = dir / "run";
  const auto r = run(kBin,
                     "--scene " + (kScenes / "uniaxial_tension.ini").string() +
                         " --set mca.material=map --set mca.phase_map=/nonexistent/map.h5" +
                         " --set import.image=" + image.string() + " --out " + out.string(),
                     "import_twice");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.stderr_lines.size(), 1u);
  EXPECT_NE(r.stderr_lines[0].find("import.image"), std::string::npos);
  EXPECT_TRUE(empty_or_absent(out));
}

TEST(McaCli, SpecialFilesAsInputsAreOneLineInputErrors) {
  // A device where a scene or material file is expected would be read forever (/dev/zero never
  // ends); a directory reads as nothing. Both end at once with exit 2, one line naming the key
  // and what was found, and nothing written.
  const fs::path scene = kScenes / "three_point_bending.ini";
  struct Case {
    std::string args, key, found;
  };
  const std::vector<Case> cases = {
      {"--scene /dev/zero", "/dev/zero", "not a regular file"},
      {"--scene " + fs::temp_directory_path().string(), fs::temp_directory_path().string(),
       "is a directory"},
      {"--scene " + scene.string() + " --set materials.binder=/dev/zero", "materials.binder",
       "not a regular file"},
      {"--scene " + scene.string() +
           " --set materials.ceramic=" + fs::temp_directory_path().string(),
       "materials.ceramic", "is a directory"},
  };
  for (const Case& c : cases) {
    const fs::path out = scratch("mca_special");
    const auto r = run(kBin, c.args + " --out " + out.string(), "special");
    EXPECT_EQ(r.exit_code, 2) << c.args;
    ASSERT_EQ(r.stderr_lines.size(), 1u) << c.args;
    EXPECT_NE(r.stderr_lines[0].find(c.key), std::string::npos) << r.stderr_lines[0];
    EXPECT_NE(r.stderr_lines[0].find(c.found), std::string::npos) << r.stderr_lines[0];
    EXPECT_TRUE(empty_or_absent(out)) << c.args;
  }
}
