// The stages of the MCA time step one by one (mca/solver/src/stages/), each on one or two
// automata against a value computed by hand from the formulation (docs/theory/mca-formulation.md,
// plasticity.md, fracture.md): the penalty-contact law, one stretched and one sheared pair, the
// mean-stress increment of a uniform expansion, one return-map step, one break, a cell-list
// contact and the velocity-Verlet kicks.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cermet/mca/lattice.hpp"
#include "mca_test_support.hpp"
#include "stages/automaton_update.hpp"
#include "stages/contacts.hpp"
#include "stages/integration.hpp"
#include "stages/lattice_kernels.hpp"
#include "stages/penalty_contact.hpp"

using namespace cermet::mca;
using namespace cermet::mca::stages;
namespace mx = cermet::mixture;

namespace {

// Hand values are formed from the same doubles in another order: a few ulps apart.
constexpr double kRoundOff = 1e-13;

void expect_relative(double value, double expected, double tolerance, const char* what) {
  EXPECT_NEAR(value, expected, tolerance * std::abs(expected)) << what;
}

/// Two automata a distance d apart along x, linked by pair 0 (q_i = q_j = d/2), with shear
/// moduli G_i, G_j, no many-body coupling (D = 0) and the step's displacement of j given.
struct OnePair {
  double d = 1e-6;
  std::vector<double> q_i{0.5e-6}, q_j{0.5e-6};
  std::vector<double> ref_x{0.0, 1e-6}, ref_y{0.0, 0.0};
  std::vector<double> ux{0.0, 0.0}, uy{0.0, 0.0}, dx{0.0, 0.0}, dy{0.0, 0.0}, dtheta{0.0, 0.0};
  std::vector<double> shear;
  std::vector<std::uint8_t> state{std::uint8_t(PairState::Linked)};
  std::vector<double> nx{0.0}, ny{0.0}, deps_i{0.0}, deps_j{0.0}, sigma{0.0}, tau{0.0}, dl{0.0};
  std::vector<double> mean_coupling{0.0, 0.0}, mean_increment{0.0, 0.0};

  OnePair(double g_i, double g_j) : shear{g_i, g_j} {}

  void move_j(double step_x_m, double step_y_m) {
    dx[1] = step_x_m;
    dy[1] = step_y_m;
    ux[1] += step_x_m;
    uy[1] += step_y_m;
  }
  void step() {
    const MotionView m{q_i.data(), q_j.data(), ref_x.data(), ref_y.data(),  ux.data(),
                       uy.data(),  dx.data(),  dy.data(),    dtheta.data(), shear.data()};
    const PairRun run{0, 0, 1, 1};
    pair_kinematics<true>({m, state.data(), nx.data(), ny.data(), deps_i.data(), deps_j.data()},
                          &run, &run + 1);
    pair_update<true>({m, state.data(), mean_coupling.data(), mean_increment.data(), sigma.data(),
                       tau.data(), dl.data()},
                      &run, &run + 1);
  }
};

KernelMaterial binder_kernel() {
  return make_kernel_material(test_support::nicr(), cermet::scene::PlaneModel::PlaneStress, 0.0);
}

}  // namespace

// σ = M_n·g/L in compression only; τ = τ_old + M_t·Δs/L capped at μ|σ|; the slip beyond the cap
// dissipates S·|τ|·|τ_trial − τ|·L/M_t.
TEST(Stages, PenaltyContactIsLinearInCompressionAndCoulombInShear) {
  const PenaltyLaw law{200e9, 160e9, 1e-6};
  const double S = 0.5e-6;
  const ContactTraction open = penalty_contact(law, 1e-12, 5e6, 1e-9, 0.3, S);
  EXPECT_EQ(open.sigma_Pa, 0.0);
  EXPECT_EQ(open.tau_Pa, 0.0);
  EXPECT_EQ(open.slip_work_J_per_m, 0.0);

  // g = −1 nm: σ = −200 MPa, cap μ|σ| = 60 MPa. A slip of 1 nm asks for τ = 160 MPa: capped,
  // slipping by (160 − 60) MPa·L/M_t = 0.625 nm beyond the spring.
  const ContactTraction slipping = penalty_contact(law, -1e-9, 0.0, 1e-9, 0.3, S);
  expect_relative(slipping.sigma_Pa, -200e6, kRoundOff, "normal stress");
  expect_relative(slipping.tau_Pa, 60e6, kRoundOff, "capped shear");
  expect_relative(slipping.slip_work_J_per_m, S * 60e6 * 0.625e-9, kRoundOff, "slip work");
  const ContactTraction backwards = penalty_contact(law, -1e-9, 0.0, -1e-9, 0.3, S);
  expect_relative(backwards.tau_Pa, -60e6, kRoundOff, "capped shear, other direction");

  // A slip of 0.1 nm stays on the spring: τ = 16 MPa, nothing dissipated.
  const ContactTraction sticking = penalty_contact(law, -1e-9, 0.0, 1e-10, 0.3, S);
  expect_relative(sticking.tau_Pa, 16e6, kRoundOff, "sticking shear");
  EXPECT_EQ(sticking.slip_work_J_per_m, 0.0);
  // Frictionless: no shear at all.
  EXPECT_EQ(penalty_contact(law, -1e-9, 0.0, 1e-9, 0.0, S).tau_Pa, 0.0);

  expect_relative(normal_energy(law, -200e6, S), S * 1e-6 * 4e16 / 4e11, kRoundOff,
                  "normal spring energy S·L·σ²/(2M_n)");
  expect_relative(tangent_energy(law, 60e6, S), S * 1e-6 * 3.6e15 / 3.2e11, kRoundOff,
                  "tangential spring energy S·L·τ²/(2M_t)");
}

// A pair stretched by δ: both sides carry the same σ (springs in series, 2G_i·Δε_i = 2G_j·Δε_j)
// and the side elongations add up to δ, so σ = 2·δ·G_i·G_j/Q with Q = q_i·G_j + q_j·G_i; sheared
// by δ: τ = 2·δ·G_i·G_j/Q as well (Δτ = 2Δl/(q_i/G_i + q_j/G_j)).
TEST(Stages, OneStretchedAndOneShearedPairCarryTheSeriesSpringStress) {
  const double g_i = 80e9, g_j = 200e9, delta = 1e-9;
  OnePair pair(g_i, g_j);
  pair.move_j(delta, 0.0);
  pair.step();
  const double Q = 0.5e-6 * g_j + 0.5e-6 * g_i;
  const double sigma = 2.0 * delta * g_i * g_j / Q;  // 228.6 MPa
  // The elongation is computed free of cancellation, exact to round-off of δ/d = 10⁻³.
  expect_relative(pair.sigma[0], sigma, 1e-12, "sigma");
  EXPECT_EQ(pair.tau[0], 0.0);
  EXPECT_NEAR(pair.nx[0], 1.0, 1e-15);
  // The contact point moves to where the stiffer side strains less: q_i·Δε_i + q_j·Δε_j = δ.
  const double dq_i = pair.q_i[0] - 0.5e-6, dq_j = pair.q_j[0] - 0.5e-6;
  expect_relative(dq_i + dq_j, delta, 1e-9, "side elongations add up to the stretch");
  expect_relative(2.0 * g_i * dq_i / 0.5e-6, 2.0 * g_j * dq_j / 0.5e-6, 1e-9,
                  "equal stress on both sides");

  OnePair shear(g_i, g_j);
  shear.move_j(0.0, delta);
  shear.step();
  // A translation of j by δ across the pair: Δl = δ·cos θ along the turned line (θ = δ/d, so
  // (δ/d)²/2 = 5·10⁻⁷ relative), and the pair lengthens by δ²/(2d): σ/τ = δ/(2d) = 5·10⁻⁴.
  expect_relative(shear.tau[0], sigma, 1e-6, "tau");
  EXPECT_NEAR(shear.sigma[0], 0.0, 1e-3 * sigma);
  EXPECT_GT(shear.sigma[0], 0.0);
}

// A uniform expansion ε of an automaton with six faces: every face strains by ε, and
// Δσ_mean = K_eff·(S/Ω)·Σ q·Δε = K_eff·(d/√3)/(√3d²/2)·6·(d/2)·ε = 2·K_eff·ε = K_eff·tr Δε.
TEST(Stages, MeanStressIncrementOfAUniformExpansionIsBulkModulusTimesTrace) {
  const HexGeometry hex{0.3e-6};
  const double K = 123e9, eps = 1e-4;
  std::vector<double> q(6, 0.5 * hex.size_m), de(6, eps), zeros(1, 0.0);
  std::vector<double> factor{K * hex.contact_length_m() / hex.area_m2()}, out{0.0};
  FaceRun run{0, 1, {0, 1, 2, 3, 4, 5}, {1, 1, 1, 1, 1, 1}};
  mean_increment(
      {q.data(), q.data(), de.data(), de.data(), factor.data(), out.data(), zeros.data()}, &run,
      &run + 1);
  expect_relative(out[0], 2.0 * K * eps, kRoundOff, "mean-stress increment");
  // A missing face (a free surface) reads zeros: five sixths of it.
  run.side[3] = 0;
  mean_increment(
      {q.data(), q.data(), de.data(), de.data(), factor.data(), out.data(), zeros.data()}, &run,
      &run + 1);
  expect_relative(out[0], 2.0 * K * eps * 5.0 / 6.0, kRoundOff, "five faces");
}

/// One automaton of the binder for the automaton stage, with an in-plane trial stress.
struct OneAutomaton {
  std::vector<KernelMaterial> materials{binder_kernel()};
  std::vector<std::uint16_t> material{0};
  std::vector<double> mean_increment{0.0}, mean_stress{0.0}, sxx{0.0}, syy{0.0}, sxy{0.0}, szz{0.0},
      eq_plastic_strain{0.0}, plastic_work{0.0}, centre{0.0}, centre_scale{1.0}, dev_scale{1.0};
  std::vector<std::uint8_t> yielded{0}, failed{0};
  double area_m2 = 1e-13;

  template <bool Fracture>
  void update() {
    const AutomatonUpdateView v{materials.data(),
                                material.data(),
                                mean_increment.data(),
                                mean_stress.data(),
                                sxx.data(),
                                syy.data(),
                                sxy.data(),
                                szz.data(),
                                eq_plastic_strain.data(),
                                plastic_work.data(),
                                yielded.data(),
                                centre.data(),
                                centre_scale.data(),
                                dev_scale.data(),
                                failed.data(),
                                area_m2};
    update_automata<true, Fracture, false>(v, 0, 1);
  }
};

// Below yield the trial stands; an equibiaxial trial s beyond yield returns in plane stress
// along the flow (½, ½, −1)·Δε̄_p: the in-plane stress drops by E/(1−ν)·Δε̄_p/2, so consistency
// s − E·Δε̄_p/(2(1−ν)) = σ_y0 + H·Δε̄_p gives Δε̄_p = (s − σ_y0)/(E/(2(1−ν)) + H) in closed form.
TEST(Stages, OneReturnMapStepMatchesTheEquibiaxialClosedForm) {
  OneAutomaton elastic;
  elastic.sxx[0] = elastic.syy[0] = 200e6;
  elastic.mean_stress[0] = 100e6;
  elastic.mean_increment[0] = 5e6;
  elastic.update<true>();
  EXPECT_EQ(elastic.yielded[0], 0);
  EXPECT_EQ(elastic.sxx[0], 200e6);
  EXPECT_EQ(elastic.mean_stress[0], 105e6);

  OneAutomaton plastic;
  const KernelMaterial& m = plastic.materials[0];
  const double s = 500e6, mean0 = 300e6;
  plastic.sxx[0] = plastic.syy[0] = s;
  plastic.mean_stress[0] = mean0;
  plastic.update<true>();
  const double E = m.youngs_modulus_Pa, nu = m.poisson_ratio, H = m.hardening_modulus_Pa;
  const double dep = (s - m.initial_yield_Pa) / (E / (2.0 * (1.0 - nu)) + H);
  const double returned = m.initial_yield_Pa + H * dep;
  ASSERT_EQ(plastic.yielded[0], 1);
  // The plane-stress return solves its consistency equation by Newton to 1e-12 relative.
  expect_relative(plastic.eq_plastic_strain[0], dep, 1e-9, "plastic strain increment");
  expect_relative(plastic.sxx[0], returned, 1e-9, "returned sxx");
  expect_relative(plastic.syy[0], returned, 1e-9, "returned syy");
  EXPECT_NEAR(plastic.sxy[0], 0.0, 1e-9 * returned);
  // Dissipation Ω·σ_int·Δε̄_p; the tracked σ_mean relaxes with the in-plane mean.
  expect_relative(plastic.plastic_work[0], plastic.area_m2 * returned * dep, 1e-9, "plastic work");
  expect_relative(plastic.mean_stress[0], mean0 * returned / s, 1e-9, "mean stress");
  EXPECT_EQ(plastic.failed[0], 0);

  // With the ultimate strain below the reached ε̄_p + σ/E the automaton fails (fracture on) and
  // hardens on with fracture off.
  for (const bool fracture : {true, false}) {
    OneAutomaton brittle;
    brittle.materials[0].ultimate_strain = 0.5 * dep;
    brittle.sxx[0] = brittle.syy[0] = s;
    if (fracture)
      brittle.update<true>();
    else
      brittle.update<false>();
    EXPECT_EQ(brittle.failed[0], fracture ? 1 : 0);
  }
}

/// Two binder automata and their pair for the break and contact stages.
struct TwoAutomata {
  std::vector<KernelMaterial> materials{binder_kernel()};
  AutomatonArrays a;
  PairArrays p;
  std::vector<double> zeros{0.0};
  double d = 0.3e-6;

  TwoAutomata() {
    a.resize(2);
    a.ref_x = {0.0, d};
    p.resize(1);
    p.i = {0};
    p.j = {1};
    p.q_i = {0.5 * d};
    p.q_j = {0.5 * d};
    p.nx = {1.0};
    p.ny = {0.0};
    p.type = {2};
  }
  FlaggedPairContext context(bool contact) {
    const MotionView m = motion_view_of(a, p);
    return {p, a, materials, m, 1e-9, 0.0, contact, HexGeometry{d}.contact_length_m()};
  }
};

// A bond breaking in compression keeps its normal force as a contact: its unstressed contact
// distance r0 = (q_i + q_j)/(1 + σ/M) puts the pair, where it is, at σ = M·(r − r0)/r0 = σ; a
// bond breaking in tension lets go.
TEST(Stages, ABrokenBondKeepsItsCompressionAndReleasesItsTension) {
  for (const double sigma : {-150e6, 150e6}) {
    TwoAutomata two;
    two.p.sigma = {sigma};
    two.p.tau = {20e6};
    std::vector<BreakEvent> events;
    finish_flagged_pair<true>(two.context(true), 0, events);
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].cause, BreakCause::DruckerPrager);
    EXPECT_EQ(events[0].sigma_Pa, sigma);
    EXPECT_EQ(events[0].tau_Pa, 20e6);
    EXPECT_EQ(events[0].time_s, 1e-9);
    EXPECT_EQ(events[0].type, 2);
    EXPECT_EQ(two.p.state[0], std::uint8_t(PairState::Unlinked));
    const double S = HexGeometry{two.d}.contact_length_m();
    if (sigma < 0) {
      expect_relative(two.p.sigma[0], sigma, 1e-12, "compression carried on as contact");
      expect_relative(two.p.fx[0], S * sigma, 1e-12, "force on i");
    } else {
      EXPECT_EQ(two.p.contact_gap_m[0], two.d);
      EXPECT_EQ(two.p.sigma[0], 0.0);
      EXPECT_EQ(two.p.fx[0], 0.0);
    }
    EXPECT_EQ(two.p.tau[0], 0.0);  // frictionless
    // The same pair again: unlinked now, no second record.
    finish_flagged_pair<true>(two.context(true), 0, events);
    EXPECT_EQ(events.size(), 1u);
  }
  // With contact off the broken pair carries nothing.
  TwoAutomata off;
  off.p.sigma = {-150e6};
  std::vector<BreakEvent> events;
  finish_flagged_pair<false>(off.context(false), 0, events);
  EXPECT_EQ(off.p.sigma[0], 0.0);
  EXPECT_EQ(off.p.fx[0], 0.0);
}

// Two automata that were never neighbours, 0.9·d apart: σ = M·(0.9d − d)/d = −0.1·M pushes them
// apart along their line, and the contact stores S·d·σ²/(2M).
TEST(Stages, ACellListContactPushesAlongTheLineOfCentres) {
  TwoAutomata two;
  two.a.ref_x = {0.0, 0.9 * two.d * std::cos(0.3)};
  two.a.ref_y = {0.0, 0.9 * two.d * std::sin(0.3)};
  ContactArrays ct;
  ct.i = {0};
  ct.j = {1};
  ct.tau = ct.fx = ct.fy = ct.torque = ct.energy = {0.0};
  const double S = HexGeometry{two.d}.contact_length_m();
  double slip_work = 0;
  cell_list_contact_forces<true>(ct, two.a, two.materials, two.d, 0.3, S, slip_work);
  const double M = two.materials[0].contact_modulus_Pa, sigma = -0.1 * M;
  expect_relative(ct.fx[0], S * sigma * std::cos(0.3), 1e-12, "fx on i");
  expect_relative(ct.fy[0], S * sigma * std::sin(0.3), 1e-12, "fy on i");
  expect_relative(ct.energy[0], S * two.d * sigma * sigma / (2.0 * M), 1e-12, "stored energy");
  EXPECT_EQ(ct.tau[0], 0.0);  // no slip in this step
  EXPECT_EQ(slip_work, 0.0);
  // Apart by more than d: nothing.
  two.a.ref_x[1] = 1.01 * two.d;
  two.a.ref_y[1] = 0.0;
  cell_list_contact_forces<true>(ct, two.a, two.materials, two.d, 0.3, S, slip_work);
  EXPECT_EQ(ct.fx[0], 0.0);
  EXPECT_EQ(ct.energy[0], 0.0);
}

// Velocity Verlet: v ← v + (Δt/2)·F/m, x ← x + v·Δt for a free automaton; a prescribed
// component takes λ·v_prescribed; damping multiplies the free velocity by exp(−ηΔt/2) and books
// exactly the kinetic energy it takes.
TEST(Stages, KicksAndDriftFollowVelocityVerlet) {
  AutomatonArrays a;
  a.resize(2);
  a.mass = {2.0, 3.0};
  a.inv_mass = {0.5, 1.0 / 3.0};
  a.inv_inertia = {1.0, 1.0};
  a.vx = {1.0, 0.0};
  a.vy = {-2.0, 0.0};
  a.fx = {4.0, 9.0};
  a.fy = {6.0, 9.0};
  a.torque = {0.5, 0.5};
  a.motion = {std::uint8_t(kFree), std::uint8_t(kPrescribedX)};
  a.prescribed_vx = {0.0, 5.0};
  const KickView k = kick_view_of(a);
  const DriftView dv = drift_view_of(a);
  const StepClock clock{0.1, 0.05, 1.0};
  drift<true, false>(dv, 0, 2, 0.5, clock);
  EXPECT_DOUBLE_EQ(a.vx[0], 1.0 + 0.05 * 4.0 * 0.5);   // 1.1
  EXPECT_DOUBLE_EQ(a.vy[0], -2.0 + 0.05 * 6.0 * 0.5);  // −1.85
  EXPECT_DOUBLE_EQ(a.ux[0], 0.11);
  EXPECT_DOUBLE_EQ(a.uy[0], -0.185);
  EXPECT_DOUBLE_EQ(a.omega[0], 0.05 * 0.5);
  EXPECT_DOUBLE_EQ(a.theta[0], 0.1 * 0.025);
  EXPECT_DOUBLE_EQ(a.vx[1], 2.5);               // λ·v_prescribed
  EXPECT_DOUBLE_EQ(a.vy[1], 0.05 * 9.0 / 3.0);  // the free component is kicked
  EXPECT_EQ(a.damping_work[0], 0.0);

  const double f = std::exp(-0.2);
  const StepClock damped{0.1, 0.05, f};
  const double v0x = a.vx[0] + 0.05 * 4.0 * 0.5, v0y = a.vy[0] + 0.05 * 6.0 * 0.5;
  kick<true, true>(k, 0, 2, 1.0, damped);
  EXPECT_DOUBLE_EQ(a.vx[0], v0x * f);
  EXPECT_DOUBLE_EQ(a.vy[0], v0y * f);
  EXPECT_DOUBLE_EQ(a.vx[1], 5.0);  // prescribed: not damped
  expect_relative(a.damping_work[0], 0.5 * 2.0 * (v0x * v0x + v0y * v0y) * (1.0 - f * f), 1e-14,
                  "damping work = kinetic energy taken");
}
