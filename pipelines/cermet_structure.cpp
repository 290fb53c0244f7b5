// cermet-structure — builds the multiscale structure of a TiC–NiCr cermet (seed paper, section 2)
// as a phase map: TiC mesoparticles packed to a target fraction, optionally a modified surface
// layer (dissolution and precipitation of secondary submicron TiC), narrow or wide (graded)
// interfaces and a nanoparticle content of the binder. Or it starts from a segmented micrograph
// (--import) and applies the same treatments to it.
//
// Writes DIR/phase_map.h5 (the contract of docs/theory/file-contract.md §4), DIR/phase_map.png
// (paper style, Figs. 2–4) and DIR/summary.json; nothing is left in DIR when a run fails.
//
// Steps: 1. read and check the scene (structure keys and the material law, so that a bad material
// file fails before anything is built); 2. build or import the map; 3. check the materials the map
// will ask for; 4. write the outputs through a staging folder.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cermet/io/canvas.hpp"
#include "cermet/io/errors.hpp"
#include "cermet/io/staged_output.hpp"
#include "cermet/io/summary.hpp"
#include "cermet/mixture/material_law.hpp"
#include "cermet/mixture/phase_map_io.hpp"
#include "cermet/structure/generator.hpp"
#include "cermet/structure/scene_structure.hpp"
#include "cli/cli.hpp"

namespace {

namespace po = boost::program_options;
using namespace cermet;
using Clock = std::chrono::steady_clock;

const char* kSampleRuns =
    R"(  cermet-structure --out out/narrow                      # the paper's Fig. 2 structure
  cermet-structure --scene data/scenes/structure_wide.ini --out out/wide
  cermet-structure --scene data/scenes/structure_modified.ini --out out/modified
  cermet-structure --set structure.tic_fraction=0.3 --set structure.seed=7 --out out/f30
  cermet-structure --import micrograph.pgm --set structure.pixel_um=0.05 \
                   --set import.grey_levels=0:tic,128:transition,220:binder --out out/imported
  cermet-structure --bench 5                             # time the default map, write nothing
)";

void declare(io::ParameterSchema& schema) {
  structure::declare_structure_parameters(schema);
  mixture::declare_material_law_parameters(schema);
}

void extra_options(po::options_description& desc) {
  desc.add_options()("import", po::value<std::string>(),
                     "start from a segmented micrograph (PGM/PPM/PNG) instead of packing; "
                     "overrides import.image")(
      "bench", po::value<int>(),
      "generate the scene's map N times, print the timings and write nothing");
}

/// The largest nano content the map asks for must still give a valid binder (E_t(n) < E,
/// ε_u(n) above the yield strain); transition pixels mix that binder with TiC and stay valid.
void check_materials(const mixture::MaterialLaw& law, const mixture::PhaseMap& map,
                     const io::Parameters& params) {
  float n_max = 0;
  for (float n : map.nano_fraction) n_max = std::max(n_max, n);
  try {
    law.at(mixture::Phase::Binder, 0.0, n_max);
  } catch (const io::InputError& e) {
    // The law's own message names its coefficient and limit; add the scene key that set n.
    throw io::InputError(
        io::input_message(params.origin("nano.content"), "nano.content", e.what()));
  }
}

int bench(const structure::StructureParameters& sp, const io::Parameters& params, int runs) {
  if (runs < 1 || runs > 1000)
    throw io::InputError(io::input_message(
        "command line", "--bench", std::to_string(runs) + " is out of range", "1 ... 1000"));
  std::vector<double> times;
  structure::StageTimes best;
  nlohmann::json last;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    const auto g =
        structure::blame_scene(params, [&] { return structure::generate_structure(sp); });
    times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    if (times.back() <= *std::min_element(times.begin(), times.end())) best = g.report.times;
    if (r + 1 == runs) last = g.report.to_json(g.map);
  }
  std::vector<double> sorted = times;
  std::sort(sorted.begin(), sorted.end());
  std::printf("cermet-structure bench: %d x %d pixels, %zu particles, TiC %.4f\n",
              last["map"]["nx"].get<int>(), last["map"]["ny"].get<int>(),
              last["particles"]["count"].get<std::size_t>(),
              last["tic_fraction"]["achieved"].get<double>());
  std::printf("  generation wall time over %d runs: min %.3f s, median %.3f s, max %.3f s\n", runs,
              sorted.front(), sorted[sorted.size() / 2], sorted.back());
  std::printf(
      "  fastest run by stage: packing %.3f s, rasterize %.3f s, modified layer %.3f s, "
      "interface %.3f s, nano %.3f s\n",
      best.packing_s, best.rasterize_s, best.modified_layer_s, best.interface_s, best.nano_s);
  return io::kExitOk;
}

/// "imported: TiC 0.2094, secondary TiC 0, transition 0, binder 0.7906, void 0" — the phases'
/// shares of all pixels of an imported map as written (after its treatment: a wide zone turns
/// particle and binder pixels into transition).
std::string imported_fractions_text(const nlohmann::json& shares) {
  std::string s = "imported";
  const char* sep = ": ";
  for (const auto& [key, label] : {std::pair<const char*, const char*>{"tic", "TiC"},
                                   {"tic_secondary", "secondary TiC"},
                                   {"transition", "transition"},
                                   {"binder", "binder"},
                                   {"void", "void"}}) {
    s += sep + std::string(label) + " " + io::format_number(shares.at(key).get<double>(), 4);
    sep = ", ";
  }
  return s;
}

int run(const cli::CommonOptions& opts, const io::Parameters& params, const po::variables_map& vm) {
  const auto start = Clock::now();
  // 1. Inputs.
  const structure::StructureParameters sp = structure::read_structure_parameters(params);
  const mixture::MaterialLaw law = mixture::read_material_law(params);
  if (vm.count("bench")) return bench(sp, params, vm["bench"].as<int>());

  // 2. Build, or import and treat.
  structure::SceneStructure built = structure::build_scene_structure(
      params, vm.count("import") ? std::filesystem::path(vm["import"].as<std::string>())
                                 : std::filesystem::path());
  mixture::PhaseMap& map = built.map;
  const structure::StructureReport& report = built.report;
  const std::filesystem::path& image = built.image;
  check_materials(law, map, params);
  map.generator["inputs"] = params.to_json();

  // 3. Outputs: staged, summary last.
  io::StagedOutput out(opts.out);
  mixture::write_phase_map_hdf5(map, out.file("phase_map.h5"));
  mixture::write_phase_map_png(map, out.file("phase_map.png"));
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  nlohmann::json summary = io::summary_header("cermet-structure", wall_s, /*threads=*/1);
  summary["source"] = image.empty() ? nlohmann::json("packing") : nlohmann::json(image.string());
  summary["inputs"] = params.to_json();
  summary["materials"] = {{"binder", mixture::to_json(law.binder)},
                          {"ceramic", mixture::to_json(law.ceramic)}};
  summary["results"] = report.to_json(map);
  summary["files"] = {"phase_map.h5", "phase_map.png"};
  out.commit(summary);
  if (!opts.quiet) {
    const auto& r = summary["results"];
    // A packed map is measured against its target; an imported one reports what it holds.
    const std::string tic =
        image.empty() ? "TiC " + io::format_number(r["tic_fraction"]["achieved"].get<double>(), 4) +
                            " (target " + io::format_number(sp.packing.tic_fraction, 4) + ")"
                      : imported_fractions_text(r["phase_fractions"]);
    std::fprintf(stderr,
                 "cermet-structure: %d x %d pixels, %zu particles, %s, "
                 "%d secondary particles, %zu transition pixels; area: pure binder %.4f, "
                 "transition %.4f, TiC equivalent %.4f; %.3f s -> %s\n",
                 map.nx, map.ny, r["particles"]["count"].get<std::size_t>(), tic.c_str(),
                 report.modified_layer.secondary_particles, report.interface.transition_pixels,
                 r["area_fractions"]["pure_binder"].get<double>(),
                 r["area_fractions"]["transition"].get<double>(),
                 r["area_fractions"]["tic_equivalent"].get<double>(), wall_s,
                 opts.out.string().c_str());
  }
  return io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Program program;
  program.name = "cermet-structure";
  program.description =
      "builds the phase map of a TiC-NiCr cermet: TiC mesoparticles at a target fraction, "
      "optional modified surface layer (secondary submicron TiC), narrow or wide interfaces and "
      "nanoparticle-modified binder; or imports a segmented micrograph. Writes phase_map.h5, "
      "phase_map.png and summary.json to --out.";
  program.sample_runs = kSampleRuns;
  program.declare = declare;
  program.extra_options = extra_options;
  program.body = run;
  return cli::run_program(program, argc, argv);
}
