// Plastic dissipation and the energy ledger (docs/theory/plastic-dissipation.md): the closed form
// of linear hardening in a load–unload–reload cycle of the binder, monotonicity in bending, the
// balance residual in both, and 1- vs 2-thread identity of the ledger.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cermet/mca/run_scene.hpp"
#include "cermet/mca/scenario.hpp"
#include "cermet/mca/uniaxial.hpp"
#include "cermet/mca/velocity_program.hpp"
#include "cermet/mixture/material_law.hpp"
#include "mca_test_support.hpp"

using namespace cermet::mca;
namespace mx = cermet::mixture;

namespace {

cermet::io::Parameters scene(const std::string& ini) {
  return cermet::mca::test_support::scene_from_ini(ini);
}

using test_support::SceneRun;

/// Sum of the per-automaton dissipation (the array another observer splits spatially).
double summed_plastic_work(const Model& m) {
  double w = 0;
  for (double x : m.automata.plastic_work) w += x;
  return w;
}

// A NiCr bar (data/materials/NiCr.ini: E = 210 GPa, σ_y0 = 350 MPa, E_t = 2 GPa) in plane
// stress, loaded to a grip strain of 0.01, unloaded to about zero force (0.0082: the elastic
// unloading σ/E ≈ 1.8e-3), reloaded past the first maximum to 0.016 and unloaded again (0.0142).
// Uniaxial plane stress: σ_eq = |σ_xx|, ε̄_p = |ε_p,xx|, so per unit volume
//   W_p = ∫ σ_y dε̄_p = σ_y0·ε_p + H·ε_p²/2,  H = E·E_t/(E − E_t)   (theory §2.3),
// with ε_p the residual (logarithmic) strain of the gauge section at zero force,
// ε_p = ln(1 + ε_gauge) − σ/E — kinematics and the grip reaction, not the return map's state.
TEST(Dissipation, BinderLoadUnloadReloadFollowsLinearHardening) {
  SceneRun run(scene(std::string(test_support::kBinderBarScene) +
                     "program = 0.01, 0.0082, 0.016, 0.0142\n"));
  Solver& solver = *run.solver;
  const Model& m = *run.model;
  const mx::Material nicr = mx::read_material_law(scene("")).binder;
  const double E = nicr.youngs_modulus_Pa, sy0 = nicr.yield_stress_Pa;
  const double H = E * nicr.tangent_modulus_Pa / (E - nicr.tangent_modulus_Pa);
  ASSERT_NEAR(sy0, 350e6, 1.0);  // the material the closed form is written for
  const auto times = run.scenario->results(solver)["program"]["waypoint_times_us"];
  ASSERT_EQ(times.size(), 4u);
  const double t_top1 = double(times[0]) * 1e-6, t_zero1 = double(times[1]) * 1e-6;
  const double t_end = double(times[3]) * 1e-6;
  const double ramp = 20e-9;

  // Gauge section: the automata between the gauge lines at W/4 and 3W/4.
  const auto& a = m.automata;
  double xmin = 1e300, xmax = -1e300;
  for (double x : a.ref_x) xmin = std::min(xmin, x), xmax = std::max(xmax, x);
  const double x1 = xmin + 0.25 * (xmax - xmin), x2 = xmin + 0.75 * (xmax - xmin);
  const double area = m.geometry().area_m2();
  const auto gauge_dissipation_density = [&] {
    double w = 0;
    int count = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a.ref_x[i] > x1 && a.ref_x[i] < x2) w += a.plastic_work[i] / area, ++count;
    return w / count;
  };
  const auto closed_form = [&](double eps_p) { return sy0 * eps_p + 0.5 * H * eps_p * eps_p; };
  struct AtZeroForce {
    double measured = 0, closed_form = 0, eps_p = 0, stress_Pa = 0;
  };
  const auto at_zero_force = [&](const std::vector<double>& obs) {
    AtZeroForce z;
    z.stress_Pa = obs[2] * 1e6;  // stress_grips_MPa
    z.eps_p = std::log1p(obs[0]) - z.stress_Pa / E;
    z.measured = gauge_dissipation_density();
    z.closed_form = closed_form(z.eps_p);
    return z;
  };

  // Elastic window: from the end of the first reversal (the grips move back at full speed) to
  // the reload's return to a grip strain of 0.0095, below the first maximum 0.01.
  double w_window = -1, w_window_max = 0, w_window_min = 1e300;
  double res_window0 = 0, res_window_dev = 0;
  bool reloading = false, window_done = false;
  AtZeroForce first, second;
  bool have_first = false;
  double w_prev = 0;
  bool monotone = true;
  while (solver.time_s() < t_end) {
    solver.run_steps(50);
    const auto& e = solver.update_energy();
    const std::vector<double> obs = run.scenario->observe(solver);
    const double t = solver.time_s(), grip = obs[4];
    monotone = monotone && e.plastic >= w_prev;
    w_prev = e.plastic;
    if (!have_first && t >= t_zero1) {
      first = at_zero_force(obs);
      have_first = true;
    }
    if (!window_done && t >= t_top1 + 0.5 * ramp) {
      if (w_window < 0) w_window = e.plastic, res_window0 = e.balance_residual();
      if (t > t_zero1) reloading = true;
      if (reloading && grip > 0.0095) {
        window_done = true;
      } else {
        w_window_max = std::max(w_window_max, e.plastic);
        w_window_min = std::min(w_window_min, e.plastic);
        res_window_dev = std::max(res_window_dev, std::abs(e.balance_residual() - res_window0));
      }
    }
  }
  ASSERT_TRUE(have_first && window_done);
  second = at_zero_force(run.scenario->observe(solver));
  const EnergyLedger e = solver.update_energy();
  RecordProperty("first_measured_J_per_m3", std::to_string(first.measured));
  RecordProperty("first_closed_form_J_per_m3", std::to_string(first.closed_form));
  RecordProperty("second_measured_J_per_m3", std::to_string(second.measured));
  RecordProperty("second_closed_form_J_per_m3", std::to_string(second.closed_form));
  double gauge_ep = 0;
  int gauge_n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.ref_x[i] > x1 && a.ref_x[i] < x2) gauge_ep += a.eq_plastic_strain[i], ++gauge_n;
  RecordProperty("second_gauge_mean_eq_plastic_strain", std::to_string(gauge_ep / gauge_n));
  RecordProperty("first_eps_p", std::to_string(first.eps_p));
  RecordProperty("second_eps_p", std::to_string(second.eps_p));
  RecordProperty("first_stress_MPa", std::to_string(first.stress_Pa / 1e6));
  RecordProperty("second_stress_MPa", std::to_string(second.stress_Pa / 1e6));
  RecordProperty("window_dissipation_change",
                 std::to_string((w_window_max - w_window_min) / w_window));
  RecordProperty("window_residual_change_over_external_work",
                 std::to_string(res_window_dev / e.external_work));
  RecordProperty("plastic_over_external_work", std::to_string(e.plastic / e.external_work));
  RecordProperty("residual_over_external_work",
                 std::to_string(e.balance_residual() / e.external_work));

  // Near zero force each time (|σ| < 10 % of σ_y0), so ε_p barely depends on E; the cycle
  // reached plastic strains of about 1 % and 2 %.
  EXPECT_LT(std::abs(first.stress_Pa), 0.1 * sy0);
  EXPECT_LT(std::abs(second.stress_Pa), 0.1 * sy0);
  EXPECT_GT(first.eps_p, 0.008);
  EXPECT_GT(second.eps_p, first.eps_p + 0.004);
  // The closed form within 2 % (the requirement). Measured +0.48 % and +0.52 %: the gauge
  // automata's return-map strain ε̄_p exceeds the gauge's kinematic ε_p by 0.46 % (0.017982 vs
  // 0.017899); the backward-Euler sum adds H·ΣΔε̄_p²/2, ~1e-7 relative at these steps.
  EXPECT_NEAR(first.measured, first.closed_form, 0.02 * first.closed_form);
  EXPECT_NEAR(second.measured, second.closed_form, 0.02 * second.closed_form);
  // Elastic unloading and reloading below the previous maximum dissipate nothing: no automaton
  // yields there, so no increment is added at all (measured: exactly 0). 1e-9 relative leaves
  // room only for a stray automaton at the turning point, not for any flow.
  EXPECT_LE(w_window_max - w_window_min, 1e-9 * w_window);
  // Dissipation never decreases sample by sample: each step adds Ω·σ_int·Δε̄_p ≥ 0 (no round-off
  // allowance: a sum of non-negative terms is non-decreasing in IEEE arithmetic).
  EXPECT_TRUE(monotone);
  // The ledger's total is the per-automaton array summed (what a spatial split relies on).
  EXPECT_EQ(e.plastic, summed_plastic_work(m));
  // Balance over the cycle. The residual is the gap between what the lattice's stored energy
  // loses in a return and σ:Δε_p: on the two free rows of the bar's ~24 the face-corrected tensor
  // over-states what the row carries by 1/6 (it carries 5/6, theory §5), at most
  // (2/24)·(1/6) = 1.4 % of W_p; interior automata release up to ~1 % more than they
  // dissipate (the other sign). Bound 2 % of the external work; measured −0.61 %.
  EXPECT_LT(std::abs(e.balance_residual()), 0.02 * e.external_work);
  EXPECT_GT(e.plastic, 0.9 * e.external_work);  // the cycle is mostly plastic work
  // Through the elastic window (the grips stop, reverse and reverse again) the residual stays put:
  // the grips' kinetic energy and work are counted consistently (F_grip includes m·Δv/Δt).
  // 1e-4 of the external work; measured 5e-6 (Verlet's bounded fluctuation of the vibration
  // energy).
  EXPECT_LT(res_window_dev, 1e-4 * e.external_work);
}

// A small composite beam (40 × 8 μm, 50 % TiC, d = 0.4 μm) bent to 2°: the binder yields under
// the cylinders and in the span.
TEST(Dissipation, NonNegativeAndNonDecreasingInBending) {
  SceneRun run(scene(std::string(test_support::kSmallCompositeBeamScene) + R"(
[bending]
span_um = 36
support_radius_um = 3
mandrel_radius_um = 3
velocity_m_per_s = 4
max_angle_deg = 2
)"));
  Solver& solver = *run.solver;
  const Model& m = *run.model;
  double w_prev = 0, w_min = 0;
  long samples = 0, decreases = 0;
  while (!run.scenario->finished(solver)) {
    solver.run_steps(20);
    run.scenario->observe(solver);
    const double w = solver.update_energy().plastic;
    // Sample by sample, with no round-off allowance: every step adds Ω·σ_int·Δε̄_p ≥ 0 to each
    // automaton's sum, IEEE addition of a non-negative number never decreases it, and the
    // ledger sums these in a fixed order, so its total cannot decrease either (theory §2.4).
    decreases += w < w_prev;
    w_min = std::min(w_min, w);
    w_prev = w;
    ++samples;
  }
  const EnergyLedger e = solver.update_energy();
  // Share of the dissipation in automata with a missing face (fewer than six lattice pairs: the
  // free edges and the cylinders' contact rows), where the ledger's σ:Δε_p over-states what the
  // lattice releases (theory §5).
  double w_face = 0;
  const auto& a = m.automata;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.slot_begin[i + 1] - a.slot_begin[i] < 6) w_face += a.plastic_work[i];
  const double face_share = w_face / e.plastic;
  RecordProperty("samples", std::to_string(samples));
  RecordProperty("plastic_over_external_work", std::to_string(e.plastic / e.external_work));
  RecordProperty("face_share", std::to_string(face_share));
  RecordProperty("residual_over_external_work",
                 std::to_string(e.balance_residual() / e.external_work));
  EXPECT_GT(samples, 200);
  EXPECT_EQ(decreases, 0);
  EXPECT_EQ(w_min, 0.0);  // never negative (it starts at 0 and never decreases)
  EXPECT_GT(e.plastic, 0.3 * e.external_work);  // the run is elastic-plastic, not elastic
  EXPECT_EQ(e.plastic, summed_plastic_work(m));
  // Residual bound from its mechanism (theory §5): automata with a missing face over-state their
  // release by the missing face's share, 1/6 of their dissipation on a straight edge (measured
  // 0.16–0.19 near the cylinders and on the free edges of the default beam), and the interior
  // releases up to 3 % more than it dissipates (the other sign): |residual| ≤ (share/6 + 3 %)·W_p.
  // Measured: share 0.164, residual −1.9 % of the external work (−2.3 % of W_p, bound 5.7 %).
  EXPECT_LT(std::abs(e.balance_residual()), (face_share / 6.0 + 0.03) * e.plastic);
}

TEST(VelocityProgram, VisitsItsWaypointsFromRestToRest) {
  const double rate = 1.0 / 11.7e-6, ramp = 20e-9;  // 1 m/s over 11.7 μm, the bar above
  const std::vector<double> wp{0.01, 0.0082, 0.016, 0.0142};
  const VelocityProgram prog = VelocityProgram::from_waypoints(wp, rate, ramp);
  ASSERT_EQ(prog.waypoint_times_s().size(), wp.size());
  for (std::size_t k = 0; k < wp.size(); ++k) {
    // Each waypoint is where the motion turns (or stops): exact up to round-off (1e-12).
    EXPECT_NEAR(prog.position(prog.waypoint_times_s()[k]), wp[k], 1e-12) << k;
    EXPECT_NEAR(prog.factor(prog.waypoint_times_s()[k]), 0.0, 1e-12) << k;
  }
  EXPECT_EQ(prog.factor(0.0), 0.0);  // from rest
  EXPECT_EQ(prog.factor(prog.end_time_s() * 1.001), 0.0);
  // The factor is continuous with |df/dt| ≤ π/T (a reversal's steepest slope), stays in
  // [-1, 1], and position() is its integral: a fine trapezoid sum agrees to 1e-9 of the travel.
  const int n = 200000;
  const double h = prog.end_time_s() / n;
  double integral = 0, worst_jump = 0, f_prev = prog.factor(0.0);
  for (int i = 1; i <= n; ++i) {
    const double f = prog.factor(i * h);
    EXPECT_LE(std::abs(f), 1.0);
    worst_jump = std::max(worst_jump, std::abs(f - f_prev));
    integral += 0.5 * (f + f_prev) * h * rate;
    f_prev = f;
  }
  EXPECT_LE(worst_jump, 1.01 * M_PI / ramp * h);
  EXPECT_NEAR(integral, prog.position(prog.end_time_s()), 1e-9 * 0.0214);
  EXPECT_NEAR(prog.position(prog.end_time_s()), wp.back(), 1e-12);
  // Bad programs: a repeated point, a move shorter than its ramps.
  EXPECT_THROW(VelocityProgram::from_waypoints({0.01, 0.01}, rate, ramp), std::invalid_argument);
  EXPECT_THROW(VelocityProgram::from_waypoints({0.01, 0.0099}, rate, ramp), std::invalid_argument);
  // Without ramps the motion starts, turns and stops at once; the waypoints are still exact.
  const VelocityProgram abrupt = VelocityProgram::from_waypoints({0.01, -0.002}, rate, 0.0);
  EXPECT_NEAR(abrupt.position(abrupt.waypoint_times_s()[0]), 0.01, 1e-12);
  EXPECT_NEAR(abrupt.position(abrupt.end_time_s()), -0.002, 1e-12);
}

/// A block of one material pulled (tension) or crushed at `speed` with friction on.
struct LedgerRun {
  Model model;
  EnergyLedger energy;
};
LedgerRun loaded_block(const mx::Material& material, bool ceramic, bool tension, double speed,
                       long steps, int threads) {
  LedgerRun out{test_support::block(12e-6, 6e-6, 0.3e-6, test_support::law_of(material, material),
                                    cermet::scene::PlaneModel::PlaneStress, ceramic),
                {}};
  attach_uniaxial_grips(out.model, {0.3e-6, speed, tension});
  SolverSettings st;
  st.threads = threads;
  st.min_chunk_automata = 48;  // rows of 41 automata: 19 chunks, enough to split over 2 threads
  st.effects.friction = true;
  Solver s(out.model, st);
  s.run_steps(steps);
  out.energy = s.update_energy();
  return out;
}

void expect_same_ledger(const LedgerRun& one, const LedgerRun& two) {
  EXPECT_EQ(one.model.automata.plastic_work, two.model.automata.plastic_work);
  EXPECT_EQ(one.model.pairs.slip_work, two.model.pairs.slip_work);
  EXPECT_EQ(one.energy.plastic, two.energy.plastic);
  EXPECT_EQ(one.energy.friction, two.energy.friction);
  EXPECT_EQ(one.energy.elastic, two.energy.elastic);
  EXPECT_EQ(one.energy.external_work, two.energy.external_work);
  EXPECT_EQ(one.energy.balance_residual(), two.energy.balance_residual());
}

TEST(Dissipation, LedgerIsTheSameOnOneAndTwoThreads) {
  // Bitwise: each automaton's dissipation and each pair's slip work is computed by one thread
  // from its own data, contacts are serial, and the ledger sums in id order.
  const mx::Material nicr = test_support::nicr(), tic = test_support::tic();
  const LedgerRun pulled1 = loaded_block(nicr, false, true, 20.0, 3000, 1);
  const LedgerRun pulled2 = loaded_block(nicr, false, true, 20.0, 3000, 2);
  EXPECT_GT(pulled1.energy.plastic, 0.0);
  expect_same_ledger(pulled1, pulled2);
  // A crushed ceramic block: fragments pressed together slide on each other.
  const LedgerRun crushed1 = loaded_block(tic, true, false, 10.0, 6000, 1);
  const LedgerRun crushed2 = loaded_block(tic, true, false, 10.0, 6000, 2);
  EXPECT_GT(crushed1.energy.friction, 0.0);
  expect_same_ledger(crushed1, crushed2);
}

}  // namespace
