#include "study/execute.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "cermet/io/errors.hpp"
#include "cermet/io/progress.hpp"
#include "cermet/io/summary.hpp"
#include "cermet/mca/checkpoint.hpp"
#include "cermet/mca/parameters.hpp"
#include "cermet/mca/run_scene.hpp"
#include "cermet/mixture/material_law.hpp"
#include "study/table.hpp"

namespace cermet::study {

namespace fs = std::filesystem;
using nlohmann::json;

SceneRunner scene_runner(const io::Parameters&, bool write_snapshots) {
  return [write_snapshots](const io::Parameters& p, const fs::path& dir, int threads) {
    mca::RunOptions ro;
    ro.quiet = true;  // one line per finished run is the study's progress, not the run's own
    ro.threads = threads;
    ro.write_snapshots = write_snapshots;
    // An incomplete run with a checkpoint (a study stopped by a signal) continues from it; one
    // whose checkpoint another build or scene wrote starts afresh.
    ro.resume = true;
    return mca::run_scene(p, dir, ro);
  };
}

std::string inputs_fingerprint(const json& inputs) {
  json values = json::object();
  for (const auto& [section, keys] : inputs.items()) {
    if (section == "checkpoint") continue;  // how often a run checkpoints changes no result
    for (const auto& [key, entry] : keys.items())
      values[section][key] = entry.contains("value") ? entry["value"] : entry;
  }
  return values.dump();
}

json reusable_summary(const fs::path& dir, const std::string& fingerprint,
                      const std::string& required_version) {
  std::ifstream in(dir / "summary.json");
  if (!in) return nullptr;
  json s;
  try {
    s = json::parse(in);
  } catch (const json::exception&) {
    return nullptr;
  }
  if (!s.is_object() || s.value("status", "") != "complete" || !s.contains("inputs") ||
      !s.contains("results"))
    return nullptr;
  if (!required_version.empty() && s.value("version", "") != required_version) return nullptr;
  return inputs_fingerprint(s["inputs"]) == fingerprint ? s : json(nullptr);
}

namespace {

/// Complete runs already on disk by fingerprint: OUT/runs/* first, then each --reuse-from study.
std::map<std::string, fs::path> scan_runs(const fs::path& runs_dir,
                                          const std::vector<fs::path>& others,
                                          const std::string& required_version) {
  std::map<std::string, fs::path> found;
  std::vector<fs::path> roots{runs_dir};
  for (const auto& o : others) roots.push_back(o / "runs");
  for (const auto& root : roots) {
    std::error_code ec;
    if (!fs::is_directory(root, ec)) continue;
    for (const auto& entry : fs::directory_iterator(root, ec)) {
      if (!entry.is_directory() || entry.path().filename().string().front() == '.') continue;
      std::ifstream in(entry.path() / "summary.json");
      if (!in) continue;
      try {
        const json s = json::parse(in);
        const bool version_ok =
            required_version.empty() || s.value("version", "") == required_version;
        if (s.value("status", "") == "complete" && s.contains("inputs") && s.contains("results") &&
            version_ok)
          found.emplace(inputs_fingerprint(s["inputs"]), entry.path());
      } catch (const json::exception&) {
      }
    }
  }
  return found;
}

/// Rank 0, before any run: complete runs whose inputs match a planned run but sit in another
/// folder (the plan grew or was reordered, or another study made them) are moved or copied to the
/// planned folder, so that extending a sweep reruns nothing it already has. Moves go through
/// hidden names first: a folder may be both one run's source and another's stale target.
void relocate_reusable_runs(const std::vector<PlannedRun>& plan, const fs::path& runs_dir,
                            const ExecuteOptions& opt) {
  const auto found = scan_runs(runs_dir, opt.reuse_from, opt.required_version);
  struct Move {
    fs::path source, staged, target;
    bool copy;
  };
  std::vector<Move> moves;
  std::set<fs::path> used;  // two planned runs with the same inputs take one source once
  for (const auto& run : plan) {
    const fs::path target = runs_dir / run.dir_name;
    const std::string fp = inputs_fingerprint(run.params.to_json());
    if (!reusable_summary(target, fp, opt.required_version).is_null()) continue;
    const auto it = found.find(fp);
    if (it == found.end() || !used.insert(it->second).second) continue;
    const bool own = it->second.parent_path() == runs_dir;
    moves.push_back(
        {it->second, own ? runs_dir / (".relocating_" + run.dir_name) : it->second, target, !own});
  }
  for (const auto& m : moves)
    if (!m.copy) fs::rename(m.source, m.staged);
  for (const auto& m : moves) {
    fs::remove_all(m.target);
    if (m.copy)
      fs::copy(m.source, m.target, fs::copy_options::recursive);
    else
      fs::rename(m.staged, m.target);
    if (!opt.quiet)
      std::fprintf(stderr, "%s: reusing %s (complete, same inputs) as runs/%s\n",
                   opt.program.c_str(), m.source.c_str(), m.target.filename().c_str());
  }
}

/// ", made by version X" when a reused run comes from another version of cermet than this one.
std::string version_note(const json& summary) {
  const std::string v = summary.value("version", "");
  return v == io::version_string() ? "" : ", made by version " + (v.empty() ? "?" : v);
}

std::string short_results(const json& summary) {
  const json& r = summary.contains("results") ? summary["results"] : json::object();
  const auto num = [&](const char* k) {
    return r.contains(k) && r[k].is_number() ? r[k].get<double>() : NAN;
  };
  char buf[200], angle[64];
  if (std::isfinite(num("critical_angle_deg")))
    std::snprintf(angle, sizeof angle, "%.3g deg", num("critical_angle_deg"));
  else
    std::snprintf(angle, sizeof angle, "not reached by %.3g deg", num("final_angle_deg"));
  if (r.contains("strength_normalized"))
    std::snprintf(buf, sizeof buf, "strength %.4g, critical angle %s, energy %.4g, %s",
                  num("strength_normalized"), angle, num("fracture_energy_normalized_deg"),
                  r.value("fracture_mode", std::string("?")).c_str());
  else
    std::snprintf(buf, sizeof buf, "%zu result values", r.size());
  return buf;
}

/// Empties a run folder except the run's checkpoint file (when it lies inside it).
void clear_run_folder_but_checkpoint(const fs::path& dir, const io::Parameters& params) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  const fs::path checkpoint =
      mca::checkpoint_file(mca::read_checkpoint_parameters(params), dir).lexically_normal();
  if (!fs::exists(checkpoint, ec)) {
    fs::remove_all(dir, ec);
    return;
  }
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().lexically_normal() != checkpoint) fs::remove_all(e.path(), ec);
}

}  // namespace

std::vector<json> execute_plan(const std::vector<PlannedRun>& plan, const fs::path& out_dir,
                               const ExecuteOptions& opt, const MpiSession& mpi) {
  const fs::path runs_dir = out_dir / "runs";
  // The files and settings every run reads (material files, the solver's keys) are checked for
  // every run before anything is created: an input error common to the runs is the study's exit 2
  // with nothing written, not a table of failed runs. Every rank checks the same plan alike.
  for (const auto& run : plan) {
    (void)mixture::read_material_law(run.params);
    (void)mca::read_mca_parameters(run.params);
  }
  // Rank 0 prepares the folder alone; the others wait for its word (a failure ends every rank).
  const bool created_out = !fs::exists(out_dir);
  int ok = 1;
  std::string prepare_error;
  if (mpi.rank() == 0) {
    try {
      fs::create_directories(runs_dir);
      relocate_reusable_runs(plan, runs_dir, opt);
    } catch (const std::exception& e) {
      ok = 0;
      prepare_error = e.what();
    }
  }
  if (!mpi.broadcast(ok)) {
    if (mpi.rank() == 0)
      throw io::InputError(io::input_message(runs_dir.string(), "",
                                             "cannot prepare the run folders: " + prepare_error));
    throw io::InputError("rank 0 could not prepare the run folders");
  }

  std::vector<const PlannedRun*> mine;
  for (const auto& run : plan)
    if (owner_rank(run.index, mpi.size()) == mpi.rank()) mine.push_back(&run);
  const std::string who = mpi.size() > 1 ? opt.program + " (rank " + std::to_string(mpi.rank()) +
                                               "/" + std::to_string(mpi.size()) + ")"
                                         : opt.program;
  json records = json::array();
  double computed_s = 0;
  int computed = 0;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const PlannedRun& run = *mine[k];
    const fs::path dir = runs_dir / run.dir_name;
    const auto start = std::chrono::steady_clock::now();
    json summary =
        reusable_summary(dir, inputs_fingerprint(run.params.to_json()), opt.required_version);
    const bool reused = !summary.is_null();
    std::string status = "complete", error, kind;
    if (!reused) {
      // A folder here holds an incomplete run or one with other inputs: it is this study's own
      // scratch, and leftovers of another scene must not mix with the new run's files. Its
      // checkpoint stays: the run resumes from it when it was written for these inputs.
      clear_run_folder_but_checkpoint(dir, run.params);
      try {
        summary = scene_runner(run.params, opt.write_snapshots)(run.params, dir, opt.threads);
      } catch (const mca::RunInterrupted&) {
        throw;  // a signal stops the study; rerunning it resumes this run
      } catch (const io::InputError& e) {
        status = "failed", kind = "input", error = e.what();
      } catch (const io::NumericalError& e) {
        status = "failed", kind = "numerical", error = e.what();
      } catch (const io::OutputError&) {
        throw;  // a full disk fails every later run too: the study ends here, with exit 4
      } catch (const std::exception& e) {
        status = "failed", kind = "internal", error = e.what();
      }
    }
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    json record = make_record(run, status, reused, summary, error);
    if (!kind.empty()) record["error_kind"] = kind;
    records.push_back(record);
    if (!reused) computed_s += took, ++computed;
    if (!opt.quiet) {
      const std::size_t left = mine.size() - k - 1;
      const std::string eta =
          left == 0      ? "done"
          : computed > 0 ? "ETA " + io::format_duration(computed_s / computed * double(left))
                         : "ETA unknown";
      std::string what;
      if (status != "complete")
        what = "FAILED (" + kind + "): " + error;
      else if (reused)
        what = "reused (complete, same inputs" + version_note(summary) +
               "): " + short_results(summary);
      else
        what = "done in " + io::format_duration(took) + ": " + short_results(summary);
      std::fprintf(stderr, "%s: [%zu/%zu] runs/%s %s; %s\n", who.c_str(), k + 1, mine.size(),
                   run.dir_name.c_str(), what.c_str(), eta.c_str());
    }
  }

  const auto texts = mpi.gather_text(records.dump());
  std::vector<json> all;
  if (mpi.rank() != 0) return all;
  for (const auto& t : texts)
    for (auto& r : json::parse(t)) all.push_back(std::move(r));
  std::sort(all.begin(), all.end(), [](const json& a, const json& b) {
    return a["index"].get<std::size_t>() < b["index"].get<std::size_t>();
  });
  // Every run refused its inputs (an image or map that does not exist, a structure that cannot be
  // generated): the study's input is bad, not its results. Exit 2 with the first run's message
  // and nothing written, rather than tables and plots of failures.
  const bool all_input_errors =
      !all.empty() && std::all_of(all.begin(), all.end(), [](const json& r) {
        return r.value("error_kind", "") == "input";
      });
  if (all_input_errors) {
    std::error_code ec;
    for (const auto& run : plan) fs::remove_all(runs_dir / run.dir_name, ec);
    if (fs::is_empty(runs_dir, ec)) fs::remove(runs_dir, ec);
    if (created_out && fs::is_empty(out_dir, ec)) fs::remove(out_dir, ec);
    throw io::InputError(all.front().value("error", std::string("every run refused its inputs")));
  }
  return all;
}

int exit_code_of(const std::vector<json>& records) {
  bool input = false, numerical = false, other = false;
  for (const auto& r : records) {
    if (r.value("status", "") == "complete") continue;
    const std::string kind = r.value("error_kind", "");
    input |= kind == "input";
    numerical |= kind == "numerical";
    other |= kind != "input" && kind != "numerical";
  }
  return input       ? io::kExitInputError
         : numerical ? io::kExitNumericalError
         : other     ? 1
                     : io::kExitOk;
}

}  // namespace cermet::study
