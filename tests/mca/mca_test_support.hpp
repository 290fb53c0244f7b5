#pragma once
// Small builders shared by the MCA tests: homogeneous blocks of one material.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "../support/materials.hpp"
#include "cermet/io/parameters.hpp"
#include "cermet/mca/model.hpp"
#include "cermet/mca/run_scene.hpp"
#include "cermet/mca/scenario.hpp"
#include "cermet/mca/solver.hpp"
#include "cermet/mixture/material_law.hpp"

namespace cermet::mca::test_support {

/// A scene from INI text against cermet-mca's full schema (file name "test.ini" in messages).
/// A 12 × 6 µm NiCr bar in uniaxial tension (plane stress, d = 0.3 µm, no fracture, grips
/// ramped over 20 ns to 1 m/s), ending inside [uniaxial] so that a test appends its own keys
/// (program, max_strain): the bar of the load–unload and dissipation tests.
inline constexpr const char* kBinderBarScene = R"(
[scene]
kind = uniaxial
[specimen]
width_um = 12
height_um = 6
plane = plane_stress
[mca]
material = binder
automaton_size_um = 0.3
[effects]
fracture = false
[uniaxial]
velocity_m_per_s = 1.0
grip_width_um = 0.3
ramp_time_ns = 20
)";

/// A small composite beam for bending (40 × 8 µm, 50 % TiC discs of 3 µm, d = 0.4 µm), ending
/// inside [mca] so that a test appends its own [mca] keys and its [bending] section: the beam of
/// the dissipation and boundary-stress energy tests.
inline constexpr const char* kSmallCompositeBeamScene = R"(
[scene]
kind = bending
[specimen]
width_um = 40
height_um = 8
[structure]
pixel_um = 0.1
seed = 1
tic_fraction = 0.5
particle_diameter_um = 3.0
min_gap_um = 0.3
[mca]
automaton_size_um = 0.4
)";

/// The [bending] section that bends kSmallCompositeBeamScene to 4° (span 36 µm, 3 µm cylinders,
/// 4 m/s): appended after the test's own [mca] keys.
inline constexpr const char* kSmallBeamBendingTo4Deg = R"(
[bending]
span_um = 36
support_radius_um = 3
mandrel_radius_um = 3
velocity_m_per_s = 4
max_angle_deg = 4
)";

/// The largest |E(t) − E(0)| / E(0) of the total mechanical energy over `steps` steps, sampled
/// every `every` steps: the stability measure of the time-step tests (a stable step keeps it
/// bounded, an unstable one grows it exponentially).
inline double max_relative_energy_drift(Solver& s, long steps, long every = 50) {
  const double e0 = s.energy().total_mechanical();
  double worst = 0;
  for (long n = 0; n < steps; n += every) {
    s.run_steps(every);
    worst = std::max(worst, std::abs(s.update_energy().total_mechanical() - e0) / e0);
  }
  return worst;
}

inline io::Parameters scene_from_ini(const std::string& ini) {
  io::ParameterSchema schema;
  declare_scene_parameters(schema);
  return io::Parameters::parse(schema, ini, "test.ini");
}

/// A scene's model, scenario and solver, built as cermet-mca builds them and driven by the test.
struct SceneRun {
  explicit SceneRun(const io::Parameters& p)
      : specimen(scene::read_specimen(p)),
        cfg(read_mca_parameters(p)),
        scenario(make_scenario(p, specimen)) {
    ModelOptions mo;
    mo.automaton_size_m = cfg.automaton_size_m;
    model = std::make_unique<Model>(
        build_model(prepare_phase_map(p).map, mixture::read_material_law(p), specimen, mo));
    SolverSettings st = cfg.solver;
    scenario->setup(*model, st);
    solver = std::make_unique<Solver>(*model, st);
    scenario->start(*solver);
  }
  scene::Specimen specimen;
  RunConfig cfg;
  std::unique_ptr<Scenario> scenario;
  std::unique_ptr<Model> model;
  std::unique_ptr<Solver> solver;
};

inline mixture::Material elastic_material(double E_Pa, double nu, double rho = 8000.0) {
  mixture::Material m;
  m.name = "test";
  m.youngs_modulus_Pa = E_Pa;
  m.poisson_ratio = nu;
  m.density_kg_per_m3 = rho;
  m.compressive_strength_Pa = 1e15;  // unbreakable unless a test says otherwise
  m.strength_ratio = 1.0;
  return m;
}

/// The binder and the ceramic of data/materials (tests/support/materials.hpp).
inline mixture::Material nicr() { return test_materials::nicr(); }
inline mixture::Material tic() { return test_materials::tic(); }

/// Law whose binder is `binder` and ceramic is `ceramic`.
inline mixture::MaterialLaw law_of(const mixture::Material& binder,
                                   const mixture::Material& ceramic = tic()) {
  mixture::MaterialLaw law;
  law.binder = binder;
  law.ceramic = ceramic;
  return law;
}

/// A W × H block of one material (the binder of `law`, or the ceramic when `ceramic`).
inline Model block(double width_m, double height_m, double d_m, const mixture::MaterialLaw& law,
                   scene::PlaneModel plane, bool ceramic = false) {
  scene::Specimen s;
  s.width_m = width_m;
  s.height_m = height_m;
  s.plane = plane;
  const auto map = homogeneous_map(
      s, d_m / 4, ceramic ? mixture::Phase::TiC : mixture::Phase::Binder, ceramic ? 1.0 : 0.0);
  ModelOptions o;
  o.automaton_size_m = d_m;
  return build_model(map, law, s, o);
}

inline int linked_count(const Model& m, std::size_t i) {
  int c = 0;
  const auto& a = m.automata;
  for (std::uint32_t s = a.slot_begin[i]; s < a.slot_begin[i + 1]; ++s)
    c += m.pairs.state[a.slots[s] & kSlotIndexMask] == std::uint8_t(PairState::Linked);
  return c;
}

/// Bitwise equality of the dynamic state of two runs (the thread, chunk and vector-width tests):
/// kinematics, the automata's stress state, and every pair's state and forces.
inline void expect_same_state(const Model& one, const Model& two) {
  ASSERT_EQ(one.automata.size(), two.automata.size());
  EXPECT_EQ(one.automata.ux, two.automata.ux);
  EXPECT_EQ(one.automata.vy, two.automata.vy);
  EXPECT_EQ(one.automata.omega, two.automata.omega);
  EXPECT_EQ(one.automata.sxx, two.automata.sxx);
  EXPECT_EQ(one.automata.mean_stress, two.automata.mean_stress);
  EXPECT_EQ(one.automata.eq_plastic_strain, two.automata.eq_plastic_strain);
  EXPECT_EQ(one.pairs.state, two.pairs.state);
  EXPECT_EQ(one.pairs.sigma, two.pairs.sigma);
  EXPECT_EQ(one.pairs.tau, two.pairs.tau);
  EXPECT_EQ(one.pairs.q_i, two.pairs.q_i);
}

}  // namespace cermet::mca::test_support
