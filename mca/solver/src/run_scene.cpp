#include "cermet/mca/run_scene.hpp"

#include <chrono>
#include <cstdio>

#include "cermet/io/keyed_input.hpp"
#include "cermet/io/staged_output.hpp"
#include "cermet/io/summary.hpp"
#include "cermet/mca/checkpoint.hpp"
#include "cermet/mca/parameters.hpp"
#include "cermet/mca/scenario.hpp"
#include "cermet/mca/stability.hpp"
#include "cermet/mixture/material_law.hpp"
#include "cermet/mixture/phase_map_io.hpp"
#include "cermet/structure/scene_structure.hpp"

namespace cermet::mca {

void declare_scene_parameters(io::ParameterSchema& s) {
  scene::declare_specimen_parameters(s);
  mixture::declare_material_law_parameters(s);
  structure::declare_structure_parameters(s);
  declare_mca_parameters(s);
  declare_scenario_parameters(s);
}

PreparedMap prepare_phase_map(const io::Parameters& p) {
  const RunConfig cfg = read_mca_parameters(p);
  const scene::Specimen specimen = scene::read_specimen(p);
  PreparedMap out;
  if (cfg.material_source != "map") {
    const bool ceramic = cfg.material_source == "ceramic";
    out.map = homogeneous_map(specimen, cfg.automaton_size_m / 4,
                              ceramic ? mixture::Phase::TiC : mixture::Phase::Binder,
                              ceramic ? 1.0 : 0.0);
    out.info = {{"source", cfg.material_source}};
  } else if (!cfg.phase_map.empty()) {
    if (p.has("import.image") && !p.text("import.image").empty())
      p.fail("import.image", "is set together with mca.phase_map (two structures for one run)",
             "one of mca.phase_map and import.image");
    out.map = io::read_for_key(p, "mca.phase_map",
                               [&] { return mixture::read_phase_map_hdf5(cfg.phase_map); });
    out.info = {{"source", cfg.phase_map.string()}, {"generator", out.map.generator}};
  } else {
    // A packed structure, or the micrograph of import.image (structure/scene_structure.hpp).
    structure::SceneStructure built = structure::build_scene_structure(p);
    out.info = {{"source", built.image.empty() ? std::string("generated from [structure]")
                                               : built.image.string()},
                {"structure", built.report.to_json(built.map)}};
    out.map = std::move(built.map);
  }
  return out;
}

namespace {

nlohmann::json run_scene_once(const io::Parameters& p, const std::filesystem::path& out_dir,
                              const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const scene::Specimen specimen = scene::read_specimen(p);
  const mixture::MaterialLaw law = mixture::read_material_law(p);
  check_plane_strain_poisson(law, specimen.plane, p.path("materials.binder").string(),
                             p.path("materials.ceramic").string());
  const RunConfig cfg = read_mca_parameters(p);
  auto scenario = make_scenario(p, specimen);
  PreparedMap prepared = prepare_phase_map(p);
  ModelOptions mo;
  mo.automaton_size_m = cfg.automaton_size_m;
  Model model = build_model(prepared.map, law, specimen, mo);

  io::StagedOutput out(out_dir);
  nlohmann::json result = run_simulation(model, *scenario, cfg, out, options);
  io::write_text_atomically(out.file("scene.resolved.ini"), p.to_ini());
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  nlohmann::json summary = io::summary_header("cermet-mca", wall, options.threads);
  summary["inputs"] = p.to_json();
  summary["phase_map"] = prepared.info;
  summary["materials"] = {{"binder", mixture::to_json(law.binder)},
                          {"ceramic", mixture::to_json(law.ceramic)},
                          {"distinct_automaton_materials", model.materials.size()}};
  summary["run"] = to_json(cfg);
  summary.update(result);
  out.commit(summary);
  // The run is complete: its checkpoint has nothing left to continue.
  std::error_code ec;
  std::filesystem::remove(checkpoint_file(cfg.checkpoint, out_dir), ec);
  return summary;
}

}  // namespace

nlohmann::json run_scene(const io::Parameters& p, const std::filesystem::path& out_dir,
                         const RunOptions& options) {
  if (!options.resume || !options.restart_file.empty()) return run_scene_once(p, out_dir, options);
  try {
    return run_scene_once(p, out_dir, options);
  } catch (const CheckpointRefused& e) {
    // The run's own checkpoint is stale (another build or scene): start from the beginning.
    if (!options.quiet)
      std::fprintf(stderr, "cermet-mca: not resuming: %s; running from the start\n", e.what());
    RunOptions fresh = options;
    fresh.resume = false;
    return run_scene_once(p, out_dir, fresh);
  }
}

}  // namespace cermet::mca
