#include "cermet/mca/parameters.hpp"

#include "cermet/mca/stability.hpp"

namespace cermet::mca {

void declare_mca_parameters(io::ParameterSchema& s) {
  declare_effects_parameters(s);
  s.real("mca.automaton_size_um", 0.3, 0.0, 100.0, "um",
         "Automaton size d (paper: 0.1-0.3 um for fidelity)", true);
  s.real("mca.time_step_safety", 0.25, 0.0, kMaxSafety, "",
         "k in dt = k d / c_max; the run also refuses k above 0.9 x the spin mode's limit of its "
         "materials (0.54 with TiC, 0.63 for NiCr alone; docs/theory/integration.md section 2); "
         "energy-tested default 0.25",
         true);
  declare_mass_scaling_parameters(s);
  s.choice("mca.material", "map", {"map", "binder", "ceramic"},
           "Where automata take their material: the phase map, or one phase everywhere");
  s.path("mca.phase_map", "",
         "Phase map (HDF5 from cermet-structure) when mca.material = map; absent: the map is "
         "generated from the scene's [structure] keys",
         true);
  s.real("mca.end_time_us", 0.0, 0.0, 1e6, "us", "Simulated time limit (0: the scene decides)");
  s.integer("mca.max_steps", 0, 0, 2000000000L, "Step limit (0: none)");
  s.real("mca.damping_per_us", 0.0, 0.0, 1e6, "1/us",
         "Viscous damping rate eta (F = -eta m v) when effects.damping is on");
  s.real("mca.friction", 0.3, 0.0, 10.0, "", "Coulomb coefficient of unlinked contacts");
  s.real("mca.contact_skin", 0.3, 0.01, 2.0, "", "Cell-list skin as a fraction of d");
  s.real("mca.energy_blowup_factor", 1.5, 1.0, 1e6, "",
         "Stop (exit 3) when kinetic + elastic energy exceeds this multiple of the energy put in",
         true);
  s.choice("mca.boundary_stress", "face_corrected", {"face_corrected", "patch_fit"},
           "Tensor of automata with a missing face (free surface, crack face) for the fracture "
           "criterion and the outputs: their own faces corrected by A^-1, or a linear fit over the "
           "interior automata within two links (docs/theory/boundary-stress.md)");
  s.integer("mca.seed", 1, 0, 4294967295L, "Seed of random choices in the scene");
  s.integer("output.series_points", 400, 10, 1000000, "Rows of series.csv over the run");
  s.integer("output.snapshots", 5, 0, 10000, "HDF5 snapshots over the run (0: final state only)");
  s.integer("output.energy_check_interval", 200, 1, 1000000,
            "Steps between energy bookkeeping and blow-up checks");
  declare_checkpoint_parameters(s);
}

RunConfig read_mca_parameters(const io::Parameters& p) {
  RunConfig c;
  c.solver.effects = read_effects(p);
  c.solver.time_step_safety = p.real("mca.time_step_safety");
  c.time_step_safety_origin = p.origin("mca.time_step_safety");
  c.solver.damping_per_s = p.real("mca.damping_per_us") * 1e6;
  c.solver.friction_coefficient = p.real("mca.friction");
  c.solver.contact_skin = p.real("mca.contact_skin");
  c.solver.energy_blowup_factor = p.real("mca.energy_blowup_factor");
  c.solver.boundary_stress = p.text("mca.boundary_stress") == "patch_fit"
                                 ? BoundaryStress::PatchFit
                                 : BoundaryStress::FaceCorrected;
  c.mass_scaling = read_mass_scaling(p);
  c.automaton_size_m = p.real("mca.automaton_size_um") * 1e-6;
  c.material_source = p.text("mca.material");
  if (p.has("mca.phase_map")) c.phase_map = p.path("mca.phase_map");
  c.end_time_s = p.real("mca.end_time_us") * 1e-6;
  c.max_steps = p.integer("mca.max_steps");
  c.series_points = int(p.integer("output.series_points"));
  c.snapshot_count = int(p.integer("output.snapshots"));
  c.energy_check_interval = int(p.integer("output.energy_check_interval"));
  c.seed = std::uint64_t(p.integer("mca.seed"));
  c.checkpoint = read_checkpoint_parameters(p);
  c.scene_text = checkpoint_scene_text(p);
  return c;
}

nlohmann::json to_json(const RunConfig& c) {
  return {{"automaton_size_um", c.automaton_size_m * 1e6},
          {"time_step_safety", c.solver.time_step_safety},
          {"mass_scaling", to_json(c.mass_scaling)},
          {"material_source", c.material_source},
          {"phase_map", c.phase_map.string()},
          {"effects", to_json(c.solver.effects)},
          {"damping_per_us", c.solver.damping_per_s * 1e-6},
          {"friction", c.solver.friction_coefficient},
          {"boundary_stress",
           c.solver.boundary_stress == BoundaryStress::PatchFit ? "patch_fit" : "face_corrected"},
          {"load_ramp_time_us", c.solver.load_ramp_time_s * 1e6}};
}

}  // namespace cermet::mca
