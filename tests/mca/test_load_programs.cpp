// Load programs (docs/theory/load-programs.md): the program text, the velocity program with holds,
// load–hold–unload of a linear-hardening bar against its closed form, an unload in bending along
// the elastic slope, and the step load whose grip kinetic energy is energy put in.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cermet/mca/load_program.hpp"
#include "cermet/mca/run_scene.hpp"
#include "cermet/mca/scenario.hpp"
#include "cermet/mca/uniaxial.hpp"
#include "cermet/mca/velocity_program.hpp"
#include "cermet/mixture/material_law.hpp"
#include "mca_test_support.hpp"

using namespace cermet::mca;
namespace mx = cermet::mixture;
using Step = VelocityProgram::Step;
using test_support::SceneRun;

namespace {

cermet::io::Parameters scene(const std::string& ini) { return test_support::scene_from_ini(ini); }

TEST(LoadProgram, ParsesWaypointsHoldsAndRepeats) {
  const LoadProgramLimits limits{-1.0, 1.0};
  const auto steps = parse_load_program("0.01, hold 200 ns, 0.0082, repeat 2, hold 0.1 us", limits);
  const std::vector<Step> expected{{Step::Kind::Move, 0.01},   {Step::Kind::Hold, 200e-9},
                                   {Step::Kind::Move, 0.0082}, {Step::Kind::Move, 0.01},
                                   {Step::Kind::Hold, 200e-9}, {Step::Kind::Move, 0.0082},
                                   {Step::Kind::Hold, 0.1e-6}};
  ASSERT_EQ(steps.size(), expected.size());
  for (std::size_t k = 0; k < steps.size(); ++k) {
    EXPECT_EQ(steps[k].kind, expected[k].kind) << k;
    // The unit conversion (×1e-9, ×1e-6) is one rounding: 1e-15 relative.
    EXPECT_NEAR(steps[k].value, expected[k].value, 1e-15 * std::abs(expected[k].value)) << k;
  }
  // A plain list of numbers is the waypoint list it always was.
  EXPECT_EQ(parse_load_program(" 0.01 ,0.0082,0.016 ", limits).size(), 3u);
  // Each malformed program names what is wrong; none is accepted.
  for (const char* bad : {"", "0.01,", "hold 5", "0.01, hold -1 ns", "0.01, hold 0 ns",
                          "0.01, hold 5 ms", "0.01, hold 2e6 ns", "repeat 2", "0.01, repeat 0",
                          "0.01, repeat 1.5", "0.01, repeat 1001", "2", "nan", "0.01 0.02",
                          "hold 10 ns", "0.01, unload", "0.01, 0, repeat 1000, repeat 1000"}) {
    EXPECT_THROW(parse_load_program(bad, limits), std::invalid_argument) << bad;
  }
  try {
    parse_load_program("0.01, holt 5 ns", limits);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("entry 2 'holt 5 ns'"), std::string::npos) << e.what();
  }
}

TEST(VelocityProgram, HoldsAtRestAtTheirWaypoint) {
  const double rate = 1.0 / 11.7e-6, ramp = 20e-9, hold = 100e-9;
  const std::vector<Step> steps{{Step::Kind::Hold, 30e-9}, {Step::Kind::Move, 0.01},
                                {Step::Kind::Hold, hold},  {Step::Kind::Move, 0.0082},
                                {Step::Kind::Move, 0.012}, {Step::Kind::Hold, 50e-9}};
  const VelocityProgram prog = VelocityProgram::from_steps(steps, rate, ramp);
  ASSERT_EQ(prog.holds().size(), 3u);
  ASSERT_EQ(prog.waypoint_times_s().size(), 3u);
  // The first hold is at rest at 0, the motion starts after it.
  EXPECT_EQ(prog.holds()[0].start_s, 0.0);
  EXPECT_EQ(prog.factor(20e-9), 0.0);
  // The second hold starts where the stop transition reaches the first waypoint, and the motion
  // rests there for the whole hold: f = 0 exactly, the position the waypoint (round-off, 1e-12).
  const auto& h = prog.holds()[1];
  EXPECT_EQ(h.start_s, prog.waypoint_times_s()[0]);
  EXPECT_NEAR(h.end_s - h.start_s, hold, 1e-15);
  for (int i = 0; i <= 10; ++i) {
    const double t = h.start_s + (h.end_s - h.start_s) * i / 10.0;
    EXPECT_EQ(prog.factor(t), 0.0) << i;
    EXPECT_NEAR(prog.position(t), 0.01, 1e-12) << i;
  }
  // The unloading that follows starts from rest and reverses (without a stop) at 0.0082.
  EXPECT_LT(prog.factor(h.end_s + 0.5 * ramp), 0.0);
  EXPECT_NEAR(prog.position(prog.waypoint_times_s()[1]), 0.0082, 1e-12);
  EXPECT_NEAR(prog.position(prog.waypoint_times_s()[2]), 0.012, 1e-12);
  // The program ends with the final hold, at rest at the last waypoint.
  EXPECT_NEAR(prog.end_time_s() - prog.holds()[2].start_s, 50e-9, 1e-15);
  EXPECT_NEAR(prog.position(prog.end_time_s()), 0.012, 1e-12);
  // f stays continuous (no step larger than a transition's steepest slope π/(2T) allows… ×2 for
  // a reversal: π/T) and position() is its integral (trapezoid to 1e-9 of the travel).
  const int n = 200000;
  const double dt = prog.end_time_s() / n;
  double integral = 0, worst = 0, f_prev = prog.factor(0.0);
  for (int i = 1; i <= n; ++i) {
    const double f = prog.factor(i * dt);
    worst = std::max(worst, std::abs(f - f_prev));
    integral += 0.5 * (f + f_prev) * dt * rate;
    f_prev = f;
  }
  EXPECT_LE(worst, 1.01 * M_PI / ramp * dt);
  EXPECT_NEAR(integral, 0.012, 1e-9 * 0.0218);
}

}  // namespace

namespace {

// A NiCr bar (data/materials/NiCr.ini: E = 210 GPa, σ_y = 350 MPa, E_t = 2 GPa) in plane stress
// between flat grips: loaded to a grip strain of 0.01, held there, unloaded to about zero force.
//
// Closed form (uniaxial stress, linear hardening; plane stress: σ_eq = |σ_xx|, ε̄_p = |ε_p,xx|).
// With the plastic modulus H = E·E_t/(E − E_t), on loading beyond yield
//   σ = σ_y + H·ε_p ,   ε = σ/E + ε_p
// so at the peak (hold) strain ε_peak
//   ε_p = (ε_peak − σ_y/E) / (1 + H/E) = (ε_peak − σ_y/E)·(E − E_t)/E ,   σ_peak = σ_y + H·ε_p.
// Unloading is elastic (slope E) and rate-independent plasticity has no relaxation, so
//   * during the hold the stress stays σ_peak (no creep in the model);
//   * the residual strain at zero force is ε_p, and from any point of the elastic unloading
//     ε_res = ε − σ/E;
//   * the plastic work per unit volume is W_p = ∫σ_y(ε̄_p) dε̄_p = σ_y·ε_p + H·ε_p²/2.
// ε is the gauge section's logarithmic strain ln(1 + ε_gauge): the lattice accumulates its
// strain increments on the current length, and at 1 % the engineering strain would differ from
// it by 5e-5, 0.6 % of ε_p.
constexpr const char* kBar = test_support::kBinderBarScene;

TEST(LoadPrograms, BarLoadHoldUnloadFollowsLinearHardening) {
  SceneRun run(scene(std::string(kBar) + "program = 0.01, hold 100 ns, 0.0082\n"));
  Solver& solver = *run.solver;
  const Model& m = *run.model;
  const mx::Material nicr = mx::read_material_law(scene("")).binder;
  const double E = nicr.youngs_modulus_Pa, sy = nicr.yield_stress_Pa, Et = nicr.tangent_modulus_Pa;
  const double H = E * Et / (E - Et);
  ASSERT_NEAR(sy, 350e6, 1.0);  // the material the numbers below are written for
  const auto program = run.scenario->results(solver)["program"];
  ASSERT_EQ(program["holds_us"].size(), 1u);
  const double hold_from = double(program["holds_us"][0][0]) * 1e-6;
  const double hold_to = double(program["holds_us"][0][1]) * 1e-6;
  const double t_end = double(program["end_time_us"]) * 1e-6;

  const auto& a = m.automata;
  double xmin = 1e300, xmax = -1e300;
  for (double x : a.ref_x) xmin = std::min(xmin, x), xmax = std::max(xmax, x);
  const double x1 = xmin + 0.25 * (xmax - xmin), x2 = xmin + 0.75 * (xmax - xmin);
  const auto gauge_dissipation_density = [&] {
    double w = 0;
    int count = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a.ref_x[i] > x1 && a.ref_x[i] < x2)
        w += a.plastic_work[i] / m.geometry().area_m2(), ++count;
    return w / count;
  };

  // The hold: stress and strain sampled every 20 steps, the first and second half apart.
  std::vector<double> stress, strain;
  std::vector<double> obs;
  double first_half = 0, second_half = 0;
  int n_first = 0, n_second = 0;
  const double mid = 0.5 * (hold_from + hold_to);
  while (solver.time_s() < t_end) {
    solver.run_steps(20);
    obs = run.scenario->observe(solver);
    const double t = solver.time_s();
    if (t < hold_from || t > hold_to) continue;
    stress.push_back(obs[2] * 1e6);
    strain.push_back(std::log1p(obs[0]));
    (t < mid ? first_half : second_half) += obs[2] * 1e6;
    ++(t < mid ? n_first : n_second);
  }
  ASSERT_GT(n_first, 50);
  ASSERT_GT(n_second, 50);
  first_half /= n_first;
  second_half /= n_second;
  double eps_peak = 0, sigma_hold = 0, swing = 0;
  for (std::size_t k = 0; k < stress.size(); ++k) eps_peak += strain[k], sigma_hold += stress[k];
  eps_peak /= double(strain.size());
  sigma_hold /= double(stress.size());
  for (double s : stress) swing = std::max(swing, std::abs(s - sigma_hold));
  const double eps_p = (eps_peak - sy / E) * (E - Et) / E;
  const double sigma_peak = sy + H * eps_p;
  const double sigma_end = obs[2] * 1e6;
  const double eps_res = std::log1p(obs[0]) - sigma_end / E;
  const double w_closed = sy * eps_p + 0.5 * H * eps_p * eps_p;
  const double w_measured = gauge_dissipation_density();
  RecordProperty("eps_peak", std::to_string(eps_peak));
  RecordProperty("sigma_hold_MPa", std::to_string(sigma_hold / 1e6));
  RecordProperty("sigma_peak_closed_form_MPa", std::to_string(sigma_peak / 1e6));
  RecordProperty("hold_drift_MPa", std::to_string((second_half - first_half) / 1e6));
  RecordProperty("hold_swing_MPa", std::to_string(swing / 1e6));
  RecordProperty("sigma_end_MPa", std::to_string(sigma_end / 1e6));
  RecordProperty("eps_res", std::to_string(eps_res));
  RecordProperty("eps_p_closed_form", std::to_string(eps_p));
  RecordProperty("w_measured", std::to_string(w_measured));
  RecordProperty("w_closed_form", std::to_string(w_closed));
  // Unloaded to near zero force (|σ| < 10 % of σ_y: ε_res hardly depends on E), from a plastic
  // strain of about 1 %.
  EXPECT_LT(std::abs(sigma_end), 0.1 * sy);
  EXPECT_GT(eps_p, 0.008);
  // Residual strain and dissipation within 2 % of the closed form (the requirement); the
  // stress of the hold within 2 % of σ_y + H·ε_p. Measured +0.13 %, +0.49 % and +0.13 %: the
  // gauge automata's return-map strain exceeds the kinematic one by ~0.4 %, as in the
  // load–unload–reload test.
  EXPECT_NEAR(eps_res, eps_p, 0.02 * eps_p);
  EXPECT_NEAR(w_measured, w_closed, 0.02 * w_closed);
  EXPECT_NEAR(sigma_hold, sigma_peak, 0.02 * sigma_peak);
  // The hold. The grips stop with a half-cosine deceleration over T = 20 ns, peak
  // a = (π/2)·v_grip/T; the inertia of half the bar then carries σ_a = ρ·(L/2)·a =
  // 8400·6e-6·(π/2)·0.5/20e-9 = 2.0 MPa, released when the grips come to rest: the ringing left
  // in the hold is at most that (measured swing 0.25 MPa). Rate-independent plasticity does not
  // relax, and the ringing is too small to push the bar further along its yield surface in a
  // way that shows, so the stress averaged over each half of the hold (50 ns, ten periods 2L/c of
  // the bar) can differ only by the unaveraged remainder of the ringing, ≤ 2.0 MPa·(4.6/50) =
  // 0.18 MPa = 5e-4 of σ. Measured 2.9e-3 MPa (8e-6).
  EXPECT_LT(swing, 2.0e6);
  EXPECT_LT(std::abs(second_half - first_half), 5e-4 * sigma_hold);
}

}  // namespace

namespace {

// Cycles (repeat): after a virgin loading to a grip strain of 0.004 the bar cycles three times
// between 0.002 and 0.0035. With isotropic hardening the yield stress after the first loading is
// σ(0.004) and the cycles' stress range (E times ~1.9e-3 of gauge strain, ~400 MPa) is below the
// 2σ_y ≈ 720 MPa reverse yielding needs, and their maximum below the first one: the cycles are
// elastic (shakedown after the first load), so no plastic work is added after the first reversal.
TEST(LoadPrograms, BarCyclesBelowItsFirstLoadAreElastic) {
  SceneRun run(scene(std::string(kBar) + "program = 0.004, repeat 1, 0.002, 0.0035, repeat 3\n"));
  Solver& solver = *run.solver;
  const auto program = run.scenario->results(solver)["program"];
  ASSERT_EQ(program["grip_strain_waypoints"].size(), 7u);  // 0.004, then (0.002, 0.0035) × 3
  // After the first reversal (its extreme at the waypoint time, its end half a ramp later) and
  // a few transit times of the bar (2.4 ns each), when the bar's last yielding automata have
  // unloaded: the bar lags its grips.
  const double t_first = double(program["waypoint_times_us"][0]) * 1e-6 + 10e-9 + 10e-9;
  const double t_end = double(program["end_time_us"]) * 1e-6;
  double w_first = -1, reached_low = 1, reached_high = 0;
  while (solver.time_s() < t_end) {
    solver.run_steps(20);
    const auto obs = run.scenario->observe(solver);
    if (w_first < 0 && solver.time_s() >= t_first) w_first = solver.update_energy().plastic;
    if (solver.time_s() > t_first) {
      reached_low = std::min(reached_low, obs[4]);
      reached_high = std::max(reached_high, obs[4]);
    }
  }
  const double w_end = solver.update_energy().plastic;
  RecordProperty("plastic_after_first_J_per_m", std::to_string(w_first));
  RecordProperty("plastic_added_in_cycles_relative", std::to_string((w_end - w_first) / w_first));
  ASSERT_GT(w_first, 0.0);  // the first loading yielded
  // The cycles visit their waypoints (grip strain sampled every 20 steps, ~1e-6 apart at this
  // rate: 1e-5).
  EXPECT_NEAR(reached_low, 0.002, 1e-5);
  EXPECT_NEAR(reached_high, 0.0035, 1e-5);
  // No flow in the cycles: no automaton returns, so nothing is added; 1e-9 relative leaves room
  // for a stray automaton at a turning point. Measured: below 1e-9 (taken right at the first
  // waypoint's time instead, 1.2e-4 — the bar's last yielding automata lag the grips by a few
  // transit times, hence the 20 ns).
  EXPECT_LE(w_end - w_first, 1e-9 * w_first);
}

/// Least-squares slope of y against x.
double slope(const std::vector<std::pair<double, double>>& xy) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = double(xy.size());
  for (const auto& [x, y] : xy) sx += x, sy += y, sxx += x * x, sxy += x * y;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// A NiCr beam (30 × 6 μm on a 26 μm span, d = 0.5 μm) bent to 1.5°, into the plastic range
// (the binder yields at 1.7e-3; the outer fibre reaches ~6e-3), and unloaded to 0.2°, where the
// mandrel has long left it. Plastic zones unload elastically and the beam's geometry has barely
// changed (fracture off), so the unloading force–travel curve is a line of the elastic loading's
// slope shifted by the permanent deflection. 0.25 m/s: the unloading from the peak load to zero
// takes ~0.3 μs, several flexural periods of this beam (~50 ns), so it is quasi-static.
TEST(LoadPrograms, BendingUnloadReturnsAlongTheElasticSlope) {
  SceneRun run(scene(R"(
[scene]
kind = bending
[specimen]
width_um = 30
height_um = 6
[mca]
material = binder
automaton_size_um = 0.5
[effects]
fracture = false
[bending]
span_um = 26
support_radius_um = 3
mandrel_radius_um = 3
velocity_m_per_s = 0.25
ramp_time_us = 0.05
program = 1.5, 0.2
)"));
  Solver& solver = *run.solver;
  const auto program = run.scenario->results(solver)["program"];
  const double t_top = double(program["waypoint_times_us"][0]) * 1e-6;
  std::vector<std::pair<double, double>> loading, unloading;  // (travel μm, force N/m)
  double f_top = 0, travel_top = 0;
  while (!run.scenario->finished(solver)) {
    solver.run_steps(20);
    const auto obs = run.scenario->observe(solver);
    (solver.time_s() <= t_top ? loading : unloading).emplace_back(obs[0], obs[2]);
    if (solver.time_s() <= t_top) f_top = obs[2], travel_top = obs[0];
  }
  const auto results = run.scenario->results(solver);
  const double k_load = results["initial_stiffness_N_per_m_per_um"]["by_mandrel_travel"];
  std::vector<std::pair<double, double>> window;
  for (const auto& [x, f] : unloading)
    if (f < 0.8 * f_top && f > 0.3 * f_top) window.emplace_back(x, f);
  ASSERT_GT(window.size(), 20u);
  const double k_unload = slope(window);
  double permanent = 0;  // travel where the unloading line reaches zero force
  {
    double mx = 0, my = 0;
    for (const auto& [x, f] : window) mx += x, my += f;
    mx /= double(window.size()), my /= double(window.size());
    permanent = mx - my / k_unload;
  }
  RecordProperty("k_load", std::to_string(k_load));
  RecordProperty("k_unload", std::to_string(k_unload));
  RecordProperty("travel_top_um", std::to_string(travel_top));
  RecordProperty("permanent_um", std::to_string(permanent));
  // The unloading slope (least squares from 80 % to 30 % of the load at the reversal) is the
  // elastic loading's (below 30 % of the peak load, the initial-slope rule). 3 %: what separates
  // them is ringing (the loading curve's jitter is ~1 % of the load), the permanent deflection's
  // change of geometry ((0.1 μm / 6 μm)² ~ 3e-4) and no reverse yielding (the stress change in
  // the unloading window is less than the 2σ_y reverse yield needs); a softened or
  // plastically-unloading beam would be tens of per cent off. Measured +0.08 %.
  EXPECT_NEAR(k_unload, k_load, 0.03 * k_load);
  // The beam yielded: the unloading line reaches zero force at a permanent travel well away from
  // the origin (an elastic beam: 0) — measured 0.10 μm of the 0.17 μm at the reversal.
  EXPECT_GT(permanent, 0.3 * travel_top);
  EXPECT_GT(solver.update_energy().plastic, 0.0);
}

}  // namespace

namespace {

// A step load: uniaxial.ramp_time_ns = 0, the grips move at ±v/2 from t = 0. The kinetic energy
// this gives the grip automata is energy put in (the ledger's initial energy), so the energy
// check does not mistake it for a blow-up (it did: "energy blow-up at step 200"), and the
// balance closes as in a ramped test.
TEST(LoadPrograms, StepLoadRunsAndItsGripKineticEnergyIsEnergyPutIn) {
  std::string ini = std::string(kBar) + "max_strain = 0.003\n";
  ini.replace(ini.find("ramp_time_ns = 20"), 17, "ramp_time_ns = 0");
  SceneRun run(scene(ini));
  Solver& solver = *run.solver;
  const auto& a = run.model->automata;
  double grip_kinetic = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.group[i] == kLeftGrip || a.group[i] == kRightGrip)
      grip_kinetic += 0.5 * a.mass[i] * 0.5 * 0.5;  // each grip at v/2 = 0.5 m/s
  ASSERT_GT(grip_kinetic, 0.0);
  // The initial energy is the grips' kinetic energy (the bar is at rest and unstrained); the
  // sum is in another order than the ledger's: 1e-12 relative.
  EXPECT_NEAR(solver.energy().initial, grip_kinetic, 1e-12 * grip_kinetic);
  long samples = 0;
  ASSERT_NO_THROW({
    while (!run.scenario->finished(solver)) {
      solver.run_steps(50);
      solver.update_energy();
      run.scenario->observe(solver);
      ++samples;
    }
  });
  EXPECT_GT(samples, 20);  // the run went on (measured 45 samples to the strain limit)
  const EnergyLedger e = solver.update_energy();
  RecordProperty("residual_over_input",
                 std::to_string(e.balance_residual() / (e.external_work + e.initial)));
  std::printf("residual %.4g of input %.4g ext %.4g initial %.4g plastic %.4g\n",
              e.balance_residual() / (e.external_work + e.initial), e.external_work + e.initial,
              e.external_work, e.initial, e.plastic);
  EXPECT_LT(std::abs(e.balance_residual()), 0.02 * (e.external_work + e.initial));
}

}  // namespace
