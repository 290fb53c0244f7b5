// Checkpoint and restart of cermet-mca (docs/user-guide.md, "Checkpoint and restart";
// docs/theory/checkpoint-restart.md): a run stopped at step k (checkpoint.stop_at_step, or a
// SIGTERM) and continued with --restart writes the same files, byte for byte, as the run that was
// never stopped — on a small composite bending beam that goes through bond breaks and contacts,
// on 1 and 2 threads, and on the uniaxial scene. A checkpoint of another scene, build or format,
// or a file that is not a checkpoint (or a truncated one), is refused with one line naming the
// file and exit 2; a checkpoint write that fails leaves the previous checkpoint as it was.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "../support/cli_runner.hpp"
#include "cermet/io/hdf5_file.hpp"

namespace fs = std::filesystem;
using namespace cermet::test_cli;

namespace {

const fs::path kBin = fs::path(CERMET_BIN_DIR) / "cermet-mca";
const fs::path kScenes = fs::path(CERMET_TEST_DATA_DIR) / "scenes";
constexpr int kCheckpointed = 75;  // cermet::mca::kExitCheckpointed

/// A 30 x 8 um composite beam (50 % TiC, weak interfaces) bent to 6 degrees at d = 0.5 um: 1071
/// automata, 13 702 steps, the first bond breaks at step ~312 and 152 break in all, so the
/// automaton contacts of the cell list are live in the second half; two periodic snapshots beside
/// the bending angles'.
std::string bending_scene() {
  return "--scene " + (kScenes / "three_point_bending.ini").string() +
         " --set specimen.width_um=30 --set specimen.height_um=8 --set bending.span_um=26"
         " --set bending.support_radius_um=3 --set bending.mandrel_radius_um=3"
         " --set mca.automaton_size_um=0.5 --set bending.max_angle_deg=6"
         " --set output.snapshots=2 --set interface.strength_ratio=0.3";
}

std::string uniaxial_scene() {
  return "--scene " + (kScenes / "uniaxial_tension.ini").string() +
         " --set uniaxial.max_strain=0.006";
}

nlohmann::json summary(const fs::path& out) {
  return nlohmann::json::parse(read_file(out / "summary.json"));
}

/// Every file of the uninterrupted run `ref` but the summary (wall times) and the snapshot file
/// (HDF5 stores object times) is byte for byte in `out`; the summary's results, ledger and counts
/// are equal, and so is every dataset of every snapshot.
void expect_same_run(const fs::path& ref, const fs::path& out) {
  std::size_t compared = 0;
  for (const auto& e : fs::directory_iterator(ref)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name == "summary.json" || name == "snapshots.h5") continue;
    ASSERT_TRUE(fs::exists(out / name)) << name;
    EXPECT_TRUE(read_file(e.path()) == read_file(out / name)) << name << " differs";
    ++compared;
  }
  EXPECT_GE(compared, 3u);  // series.csv, breaks.csv, scene.resolved.ini at least
  const auto a = summary(ref), b = summary(out);
  for (const char* key : {"results", "energy", "steps", "simulated_time_us", "snapshots", "model",
                          "stop_reason", "warnings"})
    EXPECT_EQ(a[key], b[key]) << key;
  if (!fs::exists(ref / "snapshots.h5")) return;
  const cermet::io::h5::Reader ra(ref / "snapshots.h5", "snapshots"),
      rb(out / "snapshots.h5", "snapshots");
  const int count = a["snapshots"].get<int>();
  EXPECT_GE(count, 3);
  for (int k = 0; k < count; ++k) {
    char group[32];
    std::snprintf(group, sizeof group, "/snapshot_%04d/", k);
    for (const char* field : {"position_m", "reference_position_m", "velocity_m_per_s", "stress_Pa",
                              "stress_intensity_Pa", "mean_stress_Pa", "plastic_strain",
                              "rotation_rad", "tic_fraction", "material", "phase", "particle_id",
                              "broken_bonds", "id", "crack_position_m", "crack_pair_type"}) {
      const std::string path = group + std::string(field);
      EXPECT_EQ(ra.read<double>(path, 1u << 30), rb.read<double>(path, 1u << 30)) << path;
    }
  }
  // The restarted run is complete: its checkpoint is gone.
  EXPECT_FALSE(fs::exists(out / "checkpoint.h5"));
}

/// The uninterrupted bending run, one per test (ctest runs the tests in parallel processes).
fs::path bending_reference(const std::string& tag) {
  const fs::path dir = scratch("ckpt_bending_reference_" + tag);
  const auto r = run(kBin, bending_scene() + " --out " + dir.string(), "ckpt_bending_ref_" + tag);
  EXPECT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.back());
  return dir;
}

/// Stops the run at `step` (checkpoint written, exit 75, nothing committed), then continues it.
void stop_and_restart(const std::string& scene, long step, const std::string& first_extra,
                      const std::string& second_extra, const fs::path& out) {
  const auto first = run(kBin,
                         scene + " --set checkpoint.stop_at_step=" + std::to_string(step) + " " +
                             first_extra + " --out " + out.string(),
                         out.filename().string() + "_first");
  ASSERT_EQ(first.exit_code, kCheckpointed);
  ASSERT_EQ(first.stderr_lines.size(), 1u);
  EXPECT_NE(first.stderr_lines[0].find("checkpoint of step " + std::to_string(step)),
            std::string::npos)
      << first.stderr_lines[0];
  EXPECT_TRUE(fs::exists(out / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const auto second = run(kBin,
                          scene + " --restart " + (out / "checkpoint.h5").string() + " " +
                              second_extra + " --out " + out.string(),
                          out.filename().string() + "_second");
  ASSERT_EQ(second.exit_code, 0) << (second.stderr_lines.empty() ? "" : second.stderr_lines.back());
}

TEST(McaCheckpoint, BendingRestartAfterBreaksIsBitwiseTheUninterruptedRun) {
  // Step 9001: 100+ bonds broken, automaton contacts in the cell list, mid-chunk (chunks of 34
  // steps between observations); periodic checkpoints every 2000 steps before it change nothing.
  const fs::path out = scratch("ckpt_bending_late");
  stop_and_restart(bending_scene(), 9001, "--set checkpoint.every_steps=2000", "", out);
  expect_same_run(bending_reference("late"), out);
}

TEST(McaCheckpoint, BendingRestartOnTwoThreadsIsBitwiseTheUninterruptedRun) {
  // Stopped early on two threads (before most breaks, and before the comparison-angle capture),
  // continued on two: the one-thread reference (results do not depend on the thread count).
  const fs::path out = scratch("ckpt_bending_two");
  stop_and_restart(bending_scene(), 2500, "--threads 2", "--threads 2", out);
  expect_same_run(bending_reference("two"), out);
}

TEST(McaCheckpoint, PatchFitRestartAfterBreaksIsBitwiseTheUninterruptedRun) {
  // The patch-fit boundary stresses keep a set of fitted automata that follows the broken bonds
  // (docs/theory/boundary-stress.md): a restart must rebuild it from the loaded bonds, or the
  // bonds near a crack face are tested against another stress than in the uninterrupted run.
  const std::string scene = bending_scene() + " --set mca.boundary_stress=patch_fit";
  const fs::path ref = scratch("ckpt_patch_fit_reference"), out = scratch("ckpt_patch_fit");
  const auto r = run(kBin, scene + " --out " + ref.string(), "ckpt_patch_fit_ref");
  ASSERT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.back());
  stop_and_restart(scene, 9001, "", "", out);
  expect_same_run(ref, out);
}

TEST(McaCheckpoint, UniaxialRestartIsBitwiseTheUninterruptedRun) {
  const fs::path ref = scratch("ckpt_uniaxial_reference"), out = scratch("ckpt_uniaxial");
  const auto r = run(kBin, uniaxial_scene() + " --out " + ref.string(), "ckpt_uniaxial_ref");
  ASSERT_EQ(r.exit_code, 0);
  stop_and_restart(uniaxial_scene(), 2501, "", "", out);
  expect_same_run(ref, out);
}

TEST(McaCheckpoint, SigtermWritesACheckpointAndTheRunContinuesBitwise) {
  const fs::path out = scratch("ckpt_sigterm");
  const fs::path log = scratch("ckpt_sigterm.log");
  std::vector<std::string> args = {kBin.string(), "--quiet", "--out", out.string()};
  {
    std::istringstream words(bending_scene());
    for (std::string w; words >> w;) args.push_back(w);
  }
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    std::_Exit(127);
  }
  // The signal goes once the time loop runs (series.csv staged): earlier, the default action
  // would end the program before its handler is installed.
  const auto started = [&] {
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(out, ec); !ec && it != fs::end(it);
         it.increment(ec))
      if (it->path().filename() == "series.csv") return true;
    return false;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!started() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(started());
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), kCheckpointed) << read_file(log);
  EXPECT_NE(read_file(log).find("stopped by SIGTERM"), std::string::npos) << read_file(log);
  ASSERT_TRUE(fs::exists(out / "checkpoint.h5"));
  // --resume finds the run's own checkpoint.
  const auto r = run(kBin, bending_scene() + " --resume --out " + out.string(), "ckpt_resume");
  ASSERT_EQ(r.exit_code, 0) << (r.stderr_lines.empty() ? "" : r.stderr_lines.back());
  expect_same_run(bending_reference("sigterm"), out);
}

TEST(McaCheckpoint, AFailedOrTruncatedCheckpointIsNeverTakenForAValidOne) {
  // A checkpoint write that fails halfway (the 40th checked HDF5 write of the run fails as a full
  // disk would: past the initial snapshot's 19, inside the checkpoint's ~95) ends the run with
  // exit 4 and leaves neither a checkpoint nor its temporary file.
  const fs::path ref = scratch("ckpt_atomic_reference"), out = scratch("ckpt_atomic");
  ASSERT_EQ(run(kBin, uniaxial_scene() + " --out " + ref.string(), "ckpt_atomic_ref").exit_code, 0);
  ::setenv("CERMET_TEST_HDF5_FAIL_AFTER", "40", 1);
  const auto failed =
      run(kBin, uniaxial_scene() + " --set checkpoint.every_steps=300 --out " + out.string(),
          "ckpt_atomic_fail");
  ::unsetenv("CERMET_TEST_HDF5_FAIL_AFTER");
  EXPECT_EQ(failed.exit_code, 4);
  ASSERT_EQ(failed.stderr_lines.size(), 1u);
  EXPECT_NE(failed.stderr_lines[0].find(".checkpoint.h5.writing"), std::string::npos)
      << failed.stderr_lines[0];  // it failed inside the checkpoint
  EXPECT_TRUE(empty_or_absent(out));
  // The same failure while replacing an earlier checkpoint keeps the earlier one, which still
  // continues the run bitwise.
  ASSERT_EQ(run(kBin, uniaxial_scene() + " --set checkpoint.stop_at_step=300 --out " + out.string(),
                "ckpt_atomic_first")
                .exit_code,
            kCheckpointed);
  const std::string first = read_file(out / "checkpoint.h5");
  ::setenv("CERMET_TEST_HDF5_FAIL_AFTER", "40", 1);
  const auto replace = run(kBin,
                           uniaxial_scene() + " --set checkpoint.every_steps=600 --restart " +
                               (out / "checkpoint.h5").string() + " --out " + out.string(),
                           "ckpt_atomic_replace");
  ::unsetenv("CERMET_TEST_HDF5_FAIL_AFTER");
  EXPECT_EQ(replace.exit_code, 4);
  ASSERT_EQ(replace.stderr_lines.size(), 1u);
  EXPECT_NE(replace.stderr_lines[0].find(".checkpoint.h5.writing"), std::string::npos)
      << replace.stderr_lines[0];
  EXPECT_TRUE(read_file(out / "checkpoint.h5") == first);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename(), "checkpoint.h5") << "left behind: " << e.path();
  // A truncated copy (what a non-atomic write killed halfway would leave) is refused.
  const fs::path cut = scratch("ckpt_truncated.h5");
  std::ofstream(cut, std::ios::binary) << first.substr(0, first.size() / 2);
  const auto refused = run(kBin,
                           uniaxial_scene() + " --restart " + cut.string() + " --out " +
                               scratch("ckpt_truncated_out").string(),
                           "ckpt_truncated");
  EXPECT_EQ(refused.exit_code, 2);
  ASSERT_EQ(refused.stderr_lines.size(), 1u);
  EXPECT_NE(refused.stderr_lines[0].find(cut.string()), std::string::npos)
      << refused.stderr_lines[0];
  const auto resumed = run(kBin,
                           uniaxial_scene() + " --restart " + (out / "checkpoint.h5").string() +
                               " --out " + out.string(),
                           "ckpt_atomic_resume");
  ASSERT_EQ(resumed.exit_code, 0) << (resumed.stderr_lines.empty() ? ""
                                                                   : resumed.stderr_lines.back());
  expect_same_run(ref, out);
}

/// A restart from `checkpoint` is refused: exit 2, one line naming the file and `reason`.
void expect_refused(const std::string& scene, const fs::path& checkpoint, const std::string& reason,
                    const std::string& tag) {
  const fs::path out = scratch("ckpt_refused_" + tag);
  const auto r =
      run(kBin, scene + " --restart " + checkpoint.string() + " --out " + out.string(), tag);
  EXPECT_EQ(r.exit_code, 2) << tag;
  ASSERT_EQ(r.stderr_lines.size(), 1u) << tag;
  EXPECT_NE(r.stderr_lines[0].find(checkpoint.string()), std::string::npos) << r.stderr_lines[0];
  EXPECT_NE(r.stderr_lines[0].find(reason), std::string::npos) << r.stderr_lines[0];
  EXPECT_TRUE(empty_or_absent(out)) << tag;
}

TEST(McaCheckpoint, CheckpointsOfAnotherSceneBuildOrFormatAreRefused) {
  const fs::path dir = scratch("ckpt_source");
  const auto r =
      run(kBin, uniaxial_scene() + " --set checkpoint.stop_at_step=300 --out " + dir.string(),
          "ckpt_source");
  ASSERT_EQ(r.exit_code, kCheckpointed);
  const fs::path checkpoint = dir / "checkpoint.h5";
  // Another scene: the first differing key is named.
  expect_refused(uniaxial_scene() + " --set uniaxial.velocity_m_per_s=2", checkpoint,
                 "uniaxial.velocity_m_per_s", "scene");
  // Changing only checkpoint.* keys is the same scene.
  const auto same = run(kBin,
                        uniaxial_scene() + " --set checkpoint.every_steps=1000 --restart " +
                            checkpoint.string() + " --out " + scratch("ckpt_same").string(),
                        "ckpt_same");
  EXPECT_EQ(same.exit_code, 0) << (same.stderr_lines.empty() ? "" : same.stderr_lines.back());
  // Not HDF5 at all.
  const fs::path text = scratch("ckpt_text.h5");
  std::ofstream(text) << "not a checkpoint\n";
  expect_refused(uniaxial_scene(), text, "ckpt_text.h5", "text");
  // HDF5 but another file kind, another format version, another build.
  const auto fake = [](const fs::path& file, const std::string& format, std::uint64_t version,
                       const std::string& build) {
    cermet::io::h5::Writer w(file);
    w.attribute("/", "format", format);
    w.attribute("/", "format_version", version);
    w.attribute("/", "build", build);
    w.close();
  };
  const fs::path other_kind = scratch("ckpt_kind.h5"), other_format = scratch("ckpt_format.h5"),
                 other_build = scratch("ckpt_build.h5");
  fake(other_kind, "a phase map", 1, "");
  fake(other_format, "cermet-mca checkpoint", 99, "");
  fake(other_build, "cermet-mca checkpoint", 1, "0.0.1+0000000");
  expect_refused(uniaxial_scene(), other_kind, "not a cermet-mca checkpoint", "kind");
  expect_refused(uniaxial_scene(), other_format, "format version 99", "format");
  expect_refused(uniaxial_scene(), other_build, "another build, 0.0.1+0000000", "build");
  // A missing file.
  expect_refused(uniaxial_scene(), scratch("ckpt_missing.h5"), "ckpt_missing.h5", "missing");
  // A checkpoint file that is a folder is a bad key (before the run starts).
  const auto folder = run(kBin,
                          uniaxial_scene() + " --set checkpoint.file=" + dir.string() + " --out " +
                              scratch("ckpt_folder").string(),
                          "ckpt_folder");
  EXPECT_EQ(folder.exit_code, 2);
  ASSERT_EQ(folder.stderr_lines.size(), 1u);
  EXPECT_NE(folder.stderr_lines[0].find("checkpoint.file"), std::string::npos)
      << folder.stderr_lines[0];
}

}  // namespace
