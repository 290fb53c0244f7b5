// Selective mass scaling of the stiff phase (docs/theory/mass-scaling.md): the time-step gain
// against the sound speeds of the material files, the energy ledger of a scaled bending run,
// statics that do not depend on the masses, the wave speed of scaled automata against c*, and
// the rotational stability limit on k for scaled automata.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "cermet/io/errors.hpp"
#include "cermet/mca/mass_scaling.hpp"
#include "cermet/mca/scenario.hpp"
#include "cermet/mca/uniaxial.hpp"
#include "mca_test_support.hpp"

using namespace cermet::mca;
using cermet::scene::PlaneModel;
namespace mx = cermet::mixture;
namespace fs = std::filesystem;

namespace {

/// The shipped NiCr and TiC (data/materials), the materials of every bending scene.
mx::MaterialLaw file_law() {
  const fs::path dir = fs::path(CERMET_TEST_DATA_DIR) / "materials";
  return test_support::law_of(mx::read_material(dir / "NiCr.ini"),
                              mx::read_material(dir / "TiC.ini"));
}

/// Reference sound speed sqrt((K + 4G/3)/rho) from E, nu, rho, written out here rather than
/// taken from Material::sound_speed_m_per_s.
double p_wave_speed(const mx::Material& m) {
  const double E = m.youngs_modulus_Pa, nu = m.poisson_ratio;
  const double K = E / (3 * (1 - 2 * nu)), G = E / (2 * (1 + nu));
  return std::sqrt((K + 4 * G / 3) / m.density_kg_per_m3);
}

/// A W x H block of TiC where `tic(x, y)` holds, binder elsewhere (both as in `law`).
template <class Where>
Model two_phase_block(double W, double H, double d, const mx::MaterialLaw& law, PlaneModel plane,
                      Where tic) {
  cermet::scene::Specimen s;
  s.width_m = W;
  s.height_m = H;
  s.plane = plane;
  const double px = d / 4;
  mx::PhaseMap map = homogeneous_map(s, px, mx::Phase::Binder, 0.0);
  for (int iy = 0; iy < map.ny; ++iy)
    for (int ix = 0; ix < map.nx; ++ix)
      if (tic((ix + 0.5) * px, (iy + 0.5) * px)) {
        map.phase[map.index(ix, iy)] = std::uint8_t(mx::Phase::TiC);
        map.tic_fraction[map.index(ix, iy)] = 1.0f;
      }
  ModelOptions o;
  o.automaton_size_m = d;
  return build_model(map, law, s, o);
}

MassScalingSettings stiff_phase(double target_m_per_s = 0) {
  MassScalingSettings m;
  m.mode = MassScalingMode::StiffPhase;
  m.target_wave_speed_m_per_s = target_m_per_s;
  return m;
}

SolverSettings elastic_settings() {
  SolverSettings st;
  st.effects.plasticity = st.effects.fracture = st.effects.contact = false;
  return st;
}

TEST(MassScaling, TimeStepGainIsTheSoundSpeedRatioOfTheMaterialFiles) {
  const auto law = file_law();
  const double c_b = p_wave_speed(law.binder), c_t = p_wave_speed(law.ceramic);
  const auto left_tic = [](double x, double) { return x < 6e-6; };
  Model plain = two_phase_block(12e-6, 6e-6, 0.3e-6, law, PlaneModel::PlaneStress, left_tic);
  Model scaled = two_phase_block(12e-6, 6e-6, 0.3e-6, law, PlaneModel::PlaneStress, left_tic);
  const MassScalingReport off = apply_mass_scaling(plain, MassScalingSettings{});
  const MassScalingReport r = apply_mass_scaling(scaled, stiff_phase());
  const SolverSettings st = elastic_settings();
  const double dt0 = Solver(plain, st).time_step_s(), dt1 = Solver(scaled, st).time_step_s();
  // dt = k d / c: the ratio of two such quotients, exact to a few round-offs (1e-12 relative).
  EXPECT_NEAR(dt1 / dt0, c_t / c_b, 1e-12 * c_t / c_b);
  EXPECT_NEAR(r.time_step_gain, c_t / c_b, 1e-12 * c_t / c_b);
  EXPECT_NEAR(r.target_wave_speed_m_per_s, c_b, 1e-12 * c_b);  // default c*: the binder's
  EXPECT_EQ(off.time_step_gain, 1.0);
  EXPECT_EQ(off.scaled_automata, 0u);
  // Masses: TiC automata carry rho_TiC·Omega·(c_t/c_b)^2, binder ones rho_NiCr·Omega unchanged,
  // inertia and mass by the same factor (mass·inertia_per_mass·inv_inertia = 1).
  const double s = (c_t / c_b) * (c_t / c_b), area = scaled.geometry().area_m2();
  const double jpm = scaled.geometry().inertia_per_mass_m2();
  double m0 = 0, m1 = 0;
  std::size_t n_tic = 0;
  const auto& a = scaled.automata;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool tic = a.phase[i] == std::uint8_t(mx::Phase::TiC);
    const double rho = tic ? law.ceramic.density_kg_per_m3 : law.binder.density_kg_per_m3;
    const double expected = rho * area * (tic ? s : 1.0);
    EXPECT_NEAR(a.mass[i], expected, 1e-12 * expected) << i;
    EXPECT_NEAR(a.mass[i] * a.inv_mass[i], 1.0, 1e-12) << i;
    EXPECT_NEAR(a.mass[i] * jpm * a.inv_inertia[i], 1.0, 1e-12) << i;
    EXPECT_EQ(plain.automata.mass[i], rho * area) << i;
    m0 += rho * area;
    m1 += expected;
    n_tic += tic;
  }
  EXPECT_EQ(r.scaled_automata, n_tic);
  EXPECT_GT(n_tic, 300u);
  EXPECT_NEAR(r.added_mass_fraction, (m1 - m0) / m0, 1e-12);
  // A target above every sound speed scales nothing; one below the binder's scales both phases
  // and the gain is c_TiC / c*.
  Model none = two_phase_block(12e-6, 6e-6, 0.3e-6, law, PlaneModel::PlaneStress, left_tic);
  EXPECT_EQ(apply_mass_scaling(none, stiff_phase(2 * c_t)).scaled_automata, 0u);
  EXPECT_EQ(Solver(none, st).time_step_s(), dt0);
  Model both = two_phase_block(12e-6, 6e-6, 0.3e-6, law, PlaneModel::PlaneStress, left_tic);
  const auto rb = apply_mass_scaling(both, stiff_phase(0.5 * c_b));
  EXPECT_EQ(rb.scaled_automata, both.automaton_count());
  EXPECT_NEAR(Solver(both, st).time_step_s() / dt0, c_t / (0.5 * c_b), 1e-12 * c_t / c_b * 2);
  // Twice on one model would scale twice: refused.
  EXPECT_THROW(apply_mass_scaling(both, stiff_phase()), std::logic_error);
}

/// The layered beam of the bending tests: 48 x 8 um, span 44 um, d = 0.5 um, the lower half TiC
/// (the tension side), elastic, the quasi-static start at 4 m/s, to `max_angle_deg`.
struct ScaledBendingRun {
  EnergyLedger energy;
  double kinetic_of_scaled_masses = 0;  // ½ Σ m (v² + j ω²) of the start, by hand
  double dt = 0;
};

ScaledBendingRun bend_layered_beam(bool scaled) {
  const std::string ini = R"(
[scene]
kind = bending
[specimen]
width_um = 48
height_um = 8
[mca]
automaton_size_um = 0.5
mass_scaling = )" + std::string(scaled ? "stiff_phase" : "off") +
                          R"(
[effects]
plasticity = false
fracture = false
[bending]
span_um = 44
support_radius_um = 5
mandrel_radius_um = 5
velocity_m_per_s = 4
max_angle_deg = 1
)";
  const auto p = test_support::scene_from_ini(ini);
  const auto specimen = cermet::scene::read_specimen(p);
  const auto cfg = read_mca_parameters(p);
  Model m = two_phase_block(specimen.width_m, specimen.height_m, cfg.automaton_size_m, file_law(),
                            specimen.plane, [](double, double y) { return y < 4e-6; });
  auto scenario = make_scenario(p, specimen);
  SolverSettings st = cfg.solver;
  scenario->setup(m, st);
  apply_mass_scaling(m, cfg.mass_scaling);  // as run_simulation does
  ScaledBendingRun r;
  const auto& a = m.automata;
  const double jpm = m.geometry().inertia_per_mass_m2();
  for (std::size_t i = 0; i < a.size(); ++i)
    r.kinetic_of_scaled_masses +=
        0.5 * a.mass[i] * (a.vx[i] * a.vx[i] + a.vy[i] * a.vy[i] + jpm * a.omega[i] * a.omega[i]);
  Solver solver(m, st);
  scenario->start(solver);
  r.dt = solver.time_step_s();
  const long steps = std::max(1L, long(scenario->expected_duration_s(solver) / r.dt / 200));
  scenario->observe(solver);
  while (!scenario->finished(solver)) {
    solver.run_steps(steps);
    solver.update_energy();
    scenario->observe(solver);
  }
  r.energy = solver.energy();
  return r;
}

TEST(MassScaling, LedgerClosesInAScaledBendingRunWithTheScaledMasses) {
  const ScaledBendingRun plain = bend_layered_beam(false), scaled = bend_layered_beam(true);
  EXPECT_GT(scaled.dt / plain.dt, 1.7);  // the scaling took effect (c_TiC/c_NiCr = 1.727)
  // The kinetic energy is the simulated system's: the start's quasi-static velocity field with
  // the scaled masses (the ledger's initial energy, to round-off), more than the unscaled one by
  // the added mass the field moves (half the beam is TiC, s = 2.98).
  EXPECT_NEAR(scaled.energy.initial, scaled.kinetic_of_scaled_masses,
              1e-12 * scaled.kinetic_of_scaled_masses);
  EXPECT_GT(scaled.energy.initial, 1.5 * plain.energy.initial);
  // The ledger closes as in the unscaled load-point test (test_load_points.cpp): velocity
  // Verlet's energy error is O((ω·dt)²) and ω·dt is the same k for scaled and unscaled automata
  // (the scaled TiC has ω/√s and dt·√s); the work is a trapezoid in the force. 1e-3 of the
  // energy put in bounds both there (measured 5e-5); the same bound here.
  for (const ScaledBendingRun* r : {&plain, &scaled}) {
    const double input = r->energy.external_work + r->energy.initial;
    EXPECT_GT(r->energy.external_work, 0.0);
    EXPECT_LT(std::abs(r->energy.balance_residual()), 1e-3 * input)
        << (r == &scaled ? "scaled " : "unscaled ") << r->energy.balance_residual() / input;
  }
}

/// A bimaterial bar in series (left half TiC, right half binder) pulled by its grips at 0.1 m/s
/// for 40 ns (20 ns ramp), then held; mass-proportional damping (2e9/s) settles it by 160 ns.
/// Returns σ_xx of every automaton per metre of grip travel, during the pull and at rest.
struct BarStresses {
  std::vector<double> moving, at_rest;
};

BarStresses pull_and_hold_bimaterial_bar(bool scaled) {
  Model m = two_phase_block(12e-6, 6e-6, 0.3e-6, file_law(), PlaneModel::PlaneStress,
                            [](double x, double) { return x < 6e-6; });
  attach_uniaxial_grips(m, {0.3e-6, 0.1, true});
  if (scaled) apply_mass_scaling(m, stiff_phase());
  SolverSettings st = elastic_settings();
  st.load_ramp_time_s = 20e-9;
  st.effects.damping = true;
  st.damping_per_s = 2e9;
  Solver s(m, st);
  auto& a = m.automata;
  const auto travel = [&] {
    double l = 0, r = 0;
    int nl = 0, nr = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a.group[i] == kLeftGrip) l += a.ux[i], ++nl;
      if (a.group[i] == kRightGrip) r += a.ux[i], ++nr;
    }
    return r / nr - l / nl;
  };
  const auto per_travel = [&] {
    std::vector<double> out(a.size());
    const double t = travel();
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = a.sxx[i] / t;
    return out;
  };
  BarStresses b;
  while (s.time_s() < 30e-9) s.step();
  b.moving = per_travel();
  while (s.time_s() < 40e-9) s.step();
  for (std::size_t i = 0; i < a.size(); ++i) a.prescribed_vx[i] = 0.0;  // hold
  while (s.time_s() < 160e-9) s.step();
  b.at_rest = per_travel();
  return b;
}

TEST(MassScaling, StaticStressesDoNotDependOnTheMasses) {
  const BarStresses plain = pull_and_hold_bimaterial_bar(false);
  const BarStresses scaled = pull_and_hold_bimaterial_bar(true);
  double scale = 0;
  for (double v : plain.at_rest) scale = std::max(scale, std::abs(v));
  double rest = 0, moving = 0;
  for (std::size_t i = 0; i < plain.at_rest.size(); ++i) {
    rest = std::max(rest, std::abs(scaled.at_rest[i] - plain.at_rest[i]));
    moving = std::max(moving, std::abs(scaled.moving[i] - plain.moving[i]));
  }
  // Statics hold no mass: once damped to rest, the stress per unit grip travel is the same to
  // 1e-6 of its largest value. What remains is the last of the ringing (each run's own stresses
  // still change by 9e-7 between 100 and 200 ns, by 1e-7 after 160 ns) and the path (the
  // incremental pair kinematics is geometrically nonlinear at second order in the strain, 3e-4
  // here). Measured 1.8e-7 at 160 ns (1e-6 at 100 ns, 1e-7 at 200 ns).
  EXPECT_LT(rest, 1e-6 * scale) << rest / scale;
  // While the bar is being pulled, the inertia forces differ and so do the stresses (measured
  // 5e-2 of the scale): the check above tells statics from dynamics.
  EXPECT_GT(moving, 1e-3 * scale) << moving / scale;
}

/// Arrival of a step in velocity at columns x1 and x2 of a plane-strain block of TiC: the
/// left column is driven at V along x from t = 0; the time at which the mean vx of the middle
/// rows at a column crosses V/2 (linear between steps). Returns the speed (x2 − x1)/(t2 − t1).
double step_front_speed(bool scaled) {
  const double W = 40e-6, H = 16e-6, d = 0.4e-6, V = 0.1;
  const double x1 = 10e-6, x2 = 30e-6;
  Model m = test_support::block(W, H, d, file_law(), PlaneModel::PlaneStrain, true);
  auto& a = m.automata;
  double xmin = 1e300;
  for (std::size_t i = 0; i < a.size(); ++i) xmin = std::min(xmin, a.ref_x[i]);
  std::vector<std::uint32_t> g1, g2;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.ref_x[i] < xmin + 0.75 * d) {
      a.motion[i] |= kPrescribedX;
      a.prescribed_vx[i] = V;
    }
    if (std::abs(a.ref_y[i] - 0.5 * H) > H / 6) continue;
    if (std::abs(a.ref_x[i] - x1) < 0.5 * d) g1.push_back(std::uint32_t(i));
    if (std::abs(a.ref_x[i] - x2) < 0.5 * d) g2.push_back(std::uint32_t(i));
  }
  if (scaled) apply_mass_scaling(m, stiff_phase(p_wave_speed(file_law().binder)));
  Solver s(m, elastic_settings());
  const auto mean_vx = [&](const std::vector<std::uint32_t>& g) {
    double v = 0;
    for (auto i : g) v += a.vx[i];
    return v / double(g.size());
  };
  const auto crossing = [&](const std::vector<std::uint32_t>& g) {
    double t_prev = s.time_s(), v_prev = mean_vx(g);
    while (true) {
      s.step();
      const double v = mean_vx(g);
      if (v >= 0.5 * V) return t_prev + (0.5 * V - v_prev) / (v - v_prev) * (s.time_s() - t_prev);
      t_prev = s.time_s(), v_prev = v;
    }
  };
  const auto mean_x = [&](const std::vector<std::uint32_t>& g) {
    double x = 0;
    for (auto i : g) x += a.ref_x[i];
    return x / double(g.size());
  };
  const double gx1 = mean_x(g1), gx2 = mean_x(g2);
  const double t1 = crossing(g1), t2 = crossing(g2);
  return (gx2 - gx1) / (t2 - t1);
}

TEST(MassScaling, StepFrontInAScaledTiCBlockTravelsAtTheTargetSpeed) {
  const auto law = file_law();
  const double c_t = p_wave_speed(law.ceramic), c_star = p_wave_speed(law.binder);
  const double plain = step_front_speed(false), scaled = step_front_speed(true);
  // In plane strain a plane front in the interior is uniaxial strain and moves at
  // sqrt((λ + 2G)/ρ) = sqrt((K + 4G/3)/ρ): the continuum speed, which the lattice reproduces at
  // long wavelengths (its static moduli are exact: test_patch.cpp). The half-height crossing of
  // a step spreads as t^(1/3) on a lattice but its midpoint moves at the long-wave speed; between
  // 25 and 75 automata from the edge it is within 2 % (measured 1.1 % slow in both blocks: the
  // lattice dispersion), before the relief from the free surfaces (H/3 away) reaches the middle
  // rows. An unscaled TiC block at c_TiC, a scaled one at c* (not c_TiC: 42 % apart).
  EXPECT_NEAR(plain, c_t, 0.02 * c_t);
  EXPECT_NEAR(scaled, c_star, 0.02 * c_star);
  // The scaled block is the unscaled one in a slower time (m·s, dt·√s) for a linear response;
  // both are driven at the same V, so their strains V/c differ by √s and the second-order
  // kinematics leaves a difference of the order of the strain (1e-5): measured 7e-7.
  EXPECT_NEAR(plain / scaled, c_t / c_star, 1e-5 * c_t / c_star);
}

/// A free two-phase block (TiC left, binder right) released from a random grid-scale velocity
/// field (test_energy.cpp's worst case): max |E − E0|/E0 over `steps` at safety factor k.
double free_block_fluctuation(double k, bool scale, bool only_the_time_step, long steps) {
  Model m = two_phase_block(12e-6, 6e-6, 0.3e-6, file_law(), PlaneModel::PlaneStress,
                            [](double x, double) { return x < 6e-6; });
  if (scale) apply_mass_scaling(m, stiff_phase());
  // A deliberately wrong model for the counter-check: the scaled time step with the TiC masses
  // left as they are (their effective k becomes k·c_TiC/c_NiCr).
  if (only_the_time_step) m.time_step_wave_speed_override_m_per_s = p_wave_speed(file_law().binder);
  SolverSettings st = elastic_settings();
  st.time_step_safety = k;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> v(0.0, 0.5);
  for (std::size_t i = 0; i < m.automata.size(); ++i) {
    m.automata.vx[i] = v(rng);
    m.automata.vy[i] = v(rng);
    m.automata.omega[i] = v(rng) / 0.15e-6;
  }
  Solver s(m, st);
  return test_support::max_relative_energy_drift(s, steps);
}

TEST(MassScaling, RotationalStabilityLimitOnKHoldsForScaledAutomata) {
  // Mass and inertia scaled by one s: every automaton frequency (translation and spin) falls by
  // √s while dt grows by c_max/c* = √s for the TiC, so ω·dt, and with it the rotational limit on
  // k, is unchanged. The two-phase block brackets that limit the same way scaled and unscaled:
  // bounded over 10 000 steps at k = 0.6, diverging within 50 steps at k = 0.63. (The TiC's own
  // limit is near 0.61, below the 0.697 of ν = 0.3: its larger G/M raises the spin frequency
  // against c. Measured: both stable at 0.60, both NaN at 0.62.)
  const double plain = free_block_fluctuation(0.6, false, false, 10000);
  const double scaled = free_block_fluctuation(0.6, true, false, 10000);
  // Bounded Verlet error, O((ω dt)²): measured 0.26 unscaled, 0.44 scaled at k = 0.6 for this
  // worst-case field, in the same ratio 1.7 at k = 0.25 (0.017, 0.029) and 0.5 (0.091, 0.165):
  // the same k² law, a different share of the start's energy in the fastest modes.
  EXPECT_LT(plain, 0.35);
  EXPECT_LT(scaled, 0.6);
  EXPECT_THROW(free_block_fluctuation(0.63, false, false, 10000), cermet::io::NumericalError);
  EXPECT_THROW(free_block_fluctuation(0.63, true, false, 10000), cermet::io::NumericalError);
  // Counter-check: the same time step without the scaled masses puts the TiC at
  // k = 0.6·1.73 = 1.04, beyond the limit: it blows up (the solver's energy check throws).
  EXPECT_THROW(free_block_fluctuation(0.6, false, true, 10000), cermet::io::NumericalError);
}

}  // namespace
