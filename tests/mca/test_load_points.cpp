// The load points of three-point bending (docs/theory/load-points.md): the contact laws, a load
// free of jumps, the beam's own deflection against Timoshenko's beam, the critical angle's
// fracture condition, break causes, the energy ledger and thread reproducibility.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cermet/mca/bending_gauges.hpp"
#include "cermet/mca/cylinder_contact.hpp"
#include "cermet/mca/run_scene.hpp"
#include "cermet/mca/scenario.hpp"
#include "mca_test_support.hpp"

using namespace cermet::mca;
namespace mx = cermet::mixture;
using nlohmann::json;

namespace {

/// A small homogeneous beam of one material: 48 × 8 μm, span 44 μm (L/h = 5.5), d = 0.5 μm,
/// cylinders of 5 μm, the scene's quasi-static start; `bending` adds [bending] keys.
std::string beam_scene(const std::string& bending, bool plastic = false, bool fracture = false,
                       double velocity_m_per_s = 4) {
  return std::string(R"(
[scene]
kind = bending
[specimen]
width_um = 48
height_um = 8
[mca]
material = binder
automaton_size_um = 0.5
[effects]
plasticity = )") +
         (plastic ? "true" : "false") + "\nfracture = " + (fracture ? "true" : "false") + R"(
[bending]
span_um = 44
support_radius_um = 5
mandrel_radius_um = 5
velocity_m_per_s = )" +
         std::to_string(velocity_m_per_s) + "\n" + bending + "\n";
}

struct BendingRun {
  json results;
  EnergyLedger energy;
  std::vector<double> ux, vy;
  std::size_t automata = 0;
};

/// Runs the bending scenario in-process on a homogeneous block of `law`'s binder, observing
/// `observations_per_deg` times per degree of mandrel travel (the load curve's sampling).
BendingRun run_bending(const std::string& ini, const mx::MaterialLaw& law,
                       int observations_per_deg = 200, int threads = 1,
                       std::size_t chunk_automata = 512) {
  cermet::io::ParameterSchema schema;
  declare_scene_parameters(schema);
  const auto p = cermet::io::Parameters::parse(schema, ini, "test.ini");
  const auto specimen = cermet::scene::read_specimen(p);
  const auto cfg = read_mca_parameters(p);
  Model m = test_support::block(specimen.width_m, specimen.height_m, cfg.automaton_size_m, law,
                                specimen.plane);
  auto scenario = make_scenario(p, specimen);
  SolverSettings st = cfg.solver;
  st.threads = threads;
  st.min_chunk_automata = chunk_automata;
  scenario->setup(m, st);
  Solver solver(m, st);
  scenario->start(solver);
  const double duration = scenario->expected_duration_s(solver);
  const double max_angle_deg = p.real("bending.max_angle_deg");
  const long steps =
      std::max(1L, long(duration / solver.time_step_s() / (max_angle_deg * observations_per_deg)));
  scenario->observe(solver);
  while (!scenario->finished(solver)) {
    solver.run_steps(steps);
    solver.update_energy();
    scenario->observe(solver);
  }
  BendingRun r;
  r.results = scenario->results(solver);
  r.energy = solver.energy();
  r.ux = m.automata.ux;
  r.vy = m.automata.vy;
  r.automata = m.automaton_count();
  return r;
}

mx::MaterialLaw elastic_binder() {
  return test_support::law_of(test_support::elastic_material(210e9, 0.3, 8400));
}

double jump_of(const BendingRun& r) {
  return r.results.at("load_jump").at("largest_fraction_of_load_at_1deg").get<double>();
}

TEST(LoadPoints, PadFaceLawIsC1AndItsOwnPotential) {
  const double l = 0.6e-6, R = 5e-6, k = 3e16, full = l * l / (8 * R);
  for (double d : {0.2 * full, 0.7 * full, 1.5 * full, 20 * full}) {
    const double h = 1e-6 * d;
    const auto lo = pad_face_response(d - h, l, R, k), hi = pad_face_response(d + h, l, R, k);
    const auto at = pad_face_response(d, l, R, k);
    // F = dU/dδ and K = dF/dδ by central differences: the truncation error is O(h²/δ²) ~ 1e-12
    // and round-off ~ 1e-16·U/h ~ 1e-10 of F, so 1e-7 leaves room for both.
    EXPECT_NEAR((hi.energy_J_per_m - lo.energy_J_per_m) / (2 * h), at.force_N_per_m,
                1e-7 * at.force_N_per_m);
    EXPECT_NEAR((hi.force_N_per_m - lo.force_N_per_m) / (2 * h), at.stiffness_Pa,
                1e-6 * at.stiffness_Pa);
  }
  // C1 where the whole face comes into contact: both branches meet in value and slope (the
  // closed forms agree exactly there; 1e-12 is round-off).
  const auto below = pad_face_response(full * (1 - 1e-12), l, R, k);
  const auto above = pad_face_response(full * (1 + 1e-12), l, R, k);
  EXPECT_NEAR(below.force_N_per_m, above.force_N_per_m, 1e-9 * above.force_N_per_m);
  EXPECT_NEAR(below.stiffness_Pa, above.stiffness_Pa, 1e-6 * above.stiffness_Pa);
  EXPECT_EQ(pad_face_response(0.0, l, R, k).force_N_per_m, 0.0);
  EXPECT_EQ(pad_face_response(-1e-9, l, R, k).energy_J_per_m, 0.0);
  // A flat row of faces (spacing ℓ) under the cylinder: the sum is the continuum Winkler load
  // (4/3)·k·b·δ₀ with b = √(2Rδ₀). A face wholly in contact integrates the cylinder's parabola
  // exactly (its linear term cancels over the face); only the two edge faces differ. With
  // b/ℓ = 5.3 that is 0.6 % (0.3 % at half the face length), so 1 %.
  const double delta0 = 1e-6, b = std::sqrt(2 * R * delta0);
  double sum = 0;
  for (int c = -40; c <= 40; ++c) {
    const double x = c * l + 0.3 * l;  // off-centre: no face sits at the apex
    sum += pad_face_response(delta0 - x * x / (2 * R), l, R, k).force_N_per_m;
  }
  EXPECT_NEAR(sum, 4.0 / 3.0 * k * b * delta0, 0.01 * (4.0 / 3.0 * k * b * delta0));
}

TEST(LoadPoints, PatchWeightIsC1WithUnitIntegral) {
  // ∫ψ ds over (−1, 1) = 1 (cos² averages ½ over a width 2): the trapezoid rule on 2000
  // intervals integrates this periodic, C∞ function to round-off.
  double sum = 0;
  const int n = 2000;
  for (int k = 0; k <= n; ++k) {
    const double s = -1.0 + 2.0 * k / n;
    sum += (k == 0 || k == n ? 0.5 : 1.0) * patch_weight(s).value * (2.0 / n);
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  for (double s : {-0.9, -0.3, 0.0, 0.45, 0.99}) {
    const double h = 1e-6;
    EXPECT_NEAR((patch_weight(s + h).value - patch_weight(s - h).value) / (2 * h),
                patch_weight(s).slope, 1e-8);  // O(h²) truncation and 1e-16/h round-off
  }
  // Zero with zero slope at the edges: a surface automaton enters or leaves the patch smoothly.
  EXPECT_NEAR(patch_weight(1.0 - 1e-9).value, 0.0, 1e-17);
  EXPECT_NEAR(patch_weight(1.0 - 1e-9).slope, 0.0, 1e-8);
  EXPECT_EQ(patch_weight(1.0).value, 0.0);
}

// A jump (bending_gauges.hpp): the change of the load over one sample interval beyond the mean of
// its neighbours' changes, as a fraction of the load at 1°. Tolerance 1 %: sampled 200 times per
// degree, a smooth curve gives O(h³·F‴) (a ringing of the beam's first period, ≥ 0.5° here,
// contributes < 1e-4 of its amplitude) and a kink of the slope by Δs at most h·Δs/2, which stays
// below 0.5 % even for a slope change of twice the mean slope F(1°)/1°; 1 % is a step that no
// change of slope within one interval can make.
constexpr double kJumpTolerance = 0.01;

TEST(LoadPoints, LoadHasNoJumpAsContactsAreGained) {
  // Elastic (plasticity and fracture off): the previous rule never gains a contact here — the
  // mandrel's one automaton is only indented elastically — so neither rule jumps.
  const auto old_elastic = run_bending(
      beam_scene("max_angle_deg = 1\nload_contact = automaton_penalty"), elastic_binder());
  const auto new_elastic = run_bending(beam_scene("max_angle_deg = 1"), elastic_binder());
  // The same beam of the elastic-plastic binder (fracture off): under the previous rule the one
  // automaton the mandrel touches yields under the point load until its neighbours touch, and
  // the load jumps when they do (the 2.3x jump of the default scene at 0.37-0.44 deg); the patch
  // spreads the load over the surface automata under it from the start.
  const auto old_plastic =
      run_bending(beam_scene("max_angle_deg = 1\nload_contact = automaton_penalty", true),
                  test_support::law_of(test_support::nicr()));
  const auto new_plastic = run_bending(beam_scene("max_angle_deg = 1", true),
                                       test_support::law_of(test_support::nicr()));
  RecordProperty("jump_old_elastic", std::to_string(jump_of(old_elastic)));
  RecordProperty("jump_new_elastic", std::to_string(jump_of(new_elastic)));
  RecordProperty("jump_old_plastic", std::to_string(jump_of(old_plastic)));
  RecordProperty("jump_new_plastic", std::to_string(jump_of(new_plastic)));
  std::printf("largest jump / F(1 deg): elastic old %.3g new %.3g; plastic old %.3g new %.3g\n",
              jump_of(old_elastic), jump_of(new_elastic), jump_of(old_plastic),
              jump_of(new_plastic));
  EXPECT_LT(jump_of(old_elastic), kJumpTolerance);
  EXPECT_LT(jump_of(new_elastic), kJumpTolerance);
  EXPECT_GT(jump_of(old_plastic), kJumpTolerance);  // the artefact the patch removes
  EXPECT_LT(jump_of(new_plastic), kJumpTolerance);
  EXPECT_EQ(new_plastic.results["load_contact"]["law"], "patch");
}

TEST(LoadPoints, BeamDeflectionSlopeFollowsTimoshenko) {
  // The elastic beam of binder at 1 m/s (one degree takes 0.19 us, about twice the beam's first
  // flexural period: the fit window is quasi-static to about 1 %, judged by the spread of this
  // slope over 1-4 m/s and 1-3 deg windows, 4140-4240 N/m per um).
  const auto r = run_bending(beam_scene("max_angle_deg = 1", false, false, 1.0), elastic_binder());
  const auto& k = r.results["initial_stiffness_N_per_m_per_um"];
  const double by_beam = k["by_beam_deflection"].get<double>() * 1e6;
  const double by_travel = k["by_mandrel_travel"].get<double>() * 1e6;
  // Timoshenko, three-point bending, plane stress, rectangle (κ = 5/6), per unit thickness:
  //   δ = F·L³/(48·E·I) + F·L/(4·κ·G·h),  I = h³/12,
  // with the lattice's load-carrying height: n rows of which the two free ones carry 5/6 of an
  // interior row, h = (n − 1/3)·(√3/2)·d (as the elastic-beam test of test_bending.cpp).
  const double E = 210e9, G = E / (2 * 1.3), L = 44e-6, d = 0.5e-6;
  const double rows = 18;  // rows of centres the lattice fits in 8 um at d = 0.5 um
  const double h = (rows - 1.0 / 3.0) * 0.5 * std::sqrt(3.0) * d, I = h * h * h / 12;
  const double timoshenko = 1.0 / (L * L * L / (48 * E * I) + L / (4 * (5.0 / 6.0) * G * h));
  RecordProperty("beam_slope_over_timoshenko", std::to_string(by_beam / timoshenko));
  std::printf(
      "initial stiffness: by beam deflection %.0f, by travel %.0f, Timoshenko %.0f N/m/um\n",
      by_beam * 1e-6, by_travel * 1e-6, timoshenko * 1e-6);
  // 5 %: the height rule's row quantisation (h³ moves 3 % per sixth of a row of 17.7), the fit
  // window's remaining inertia (1 %), κ = 5/6 against Cowper's 0.85 (0.2 % of a shear share of
  // 9 %) and the concentrated loads' local fields at L/h = 5.5 (about 1 %).
  EXPECT_NEAR(by_beam, timoshenko, 0.05 * timoshenko);
  // The travel adds the load points' compliance (the patch's 1.5·F/K and the specimen's local
  // indentation) to the beam's: a few per cent here, never negative.
  EXPECT_LT(by_travel, by_beam);
  EXPECT_GT(by_travel, 0.9 * by_beam);
}

TEST(LoadPoints, CriticalAngleNeedsBrokenBonds) {
  // A binder that yields but cannot break (fracture on, bonds and ultimate strain out of reach):
  // past yield the load of the ringing beam passes its peak and dips by a few per cent with no
  // bond broken. With a 2 % drop rule the previous rule reported that dip as a critical angle;
  // the load-loss rule now needs fracture.
  mx::Material unbreakable = test_support::nicr();
  unbreakable.compressive_strength_Pa = 1e15;
  unbreakable.ultimate_strain = 100;
  const auto ringing =
      run_bending(beam_scene("max_angle_deg = 1.5\ncritical_load_drop = 0.02", true, true),
                  test_support::law_of(unbreakable));
  const auto& res = ringing.results;
  ASSERT_EQ(res["broken_bonds_total"].get<long>(), 0);
  EXPECT_TRUE(res["critical_angle_deg"].is_null());
  const std::string note = res["critical_angle_note"];
  EXPECT_NE(note.find("no bond broke"), std::string::npos) << note;
  // The dip is there (the condition the old rule met): 2 % below the peak without fracture.
  EXPECT_NE(note.find("without fracture"), std::string::npos) << note;
  // A binder whose bonds break at 200 MPa: the bottom fibre cracks, the load falls, and the
  // critical angle is reported with the bonds broken by then.
  mx::Material weak = test_support::elastic_material(210e9, 0.3, 8400);
  weak.compressive_strength_Pa = 600e6;
  weak.strength_ratio = 3;
  const auto cracking =
      run_bending(beam_scene("max_angle_deg = 1.5", false, true), test_support::law_of(weak));
  EXPECT_GT(cracking.results["broken_bonds_total"].get<long>(), 0);
  ASSERT_FALSE(cracking.results["critical_angle_deg"].is_null())
      << cracking.results["critical_angle_note"];
  EXPECT_LT(cracking.results["critical_angle_deg"].get<double>(), 1.5);
}

TEST(LoadPoints, BreakCausesAreCountedApart) {
  // A 4 × 3 um block, TiC left of x = 2 um and binder right of it. One binder automaton at the
  // interface reaches its ultimate strain: every bond it holds breaks by that cause, the
  // interface ones among them, and the tally counts them apart from Drucker–Prager debonding.
  cermet::scene::Specimen s;
  s.width_m = 4e-6;
  s.height_m = 3e-6;
  const double d = 0.5e-6;
  auto map = homogeneous_map(s, d / 4, mx::Phase::Binder, 0.0);
  for (int iy = 0; iy < map.ny; ++iy)
    for (int ix = 0; ix < map.nx / 2; ++ix) {
      map.phase[map.index(ix, iy)] = std::uint8_t(mx::Phase::TiC);
      map.tic_fraction[map.index(ix, iy)] = 1.0f;
    }
  ModelOptions o;
  o.automaton_size_m = d;
  Model m = build_model(map, test_support::law_of(test_support::nicr()), s, o);
  const auto& a = m.automata;
  const auto& p = m.pairs;
  std::uint32_t victim = 0;
  std::array<long, 4> held{};
  for (std::size_t i = 0; i < a.size() && held[2] == 0; ++i) {
    std::array<long, 4> types{};
    for (std::uint32_t sl = a.slot_begin[i]; sl < a.slot_begin[i + 1]; ++sl)
      types[p.type[a.slots[sl] & kSlotIndexMask]]++;
    if (a.tic_fraction[i] == 0.0f && types[2] > 0 && types[0] > 0)
      victim = std::uint32_t(i), held = types;
  }
  ASSERT_GT(held[2], 0);
  m.automata.failed[victim] = 1;
  SolverSettings st;
  st.effects.plasticity = st.effects.fracture = true;
  Solver solver(m, st);
  solver.step();
  BreakTally tally;
  tally.update(m, solver.breaks());
  EXPECT_EQ(tally.failed_automata(), 1);
  EXPECT_EQ(tally.failed_at_interface(), 1);
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(tally.bonds(BreakCause::UltimateStrain, t), held[std::size_t(t)]) << "type " << t;
    EXPECT_EQ(tally.bonds(BreakCause::DruckerPrager, t), 0) << "type " << t;
  }
  for (const auto& e : solver.breaks()) EXPECT_EQ(e.failed_automaton, victim);
  // Ultimate-strain interface bonds are not debonding: the interface share is 0; the share of
  // interface-type breaks is what the former rule reported.
  EXPECT_EQ(tally.interface_share(), 0.0);
  const long total = held[0] + held[1] + held[2] + held[3];
  EXPECT_DOUBLE_EQ(tally.interface_share_all_causes(), double(held[2]) / double(total));
  // One Drucker–Prager interface break on top (an event as the bond stage records it): it is the
  // interface share's numerator.
  std::vector<BreakEvent> events = solver.breaks();
  BreakEvent debond;
  debond.type = std::uint8_t(mx::PairType::Interface);
  debond.cause = BreakCause::DruckerPrager;
  events.push_back(debond);
  tally.update(m, events);
  EXPECT_EQ(tally.total(), total + 1);
  EXPECT_DOUBLE_EQ(tally.interface_share(), 1.0 / double(total + 1));
  EXPECT_EQ(tally.failed_automata(), 1);  // counted once, not per event
}

TEST(LoadPoints, LedgerHoldsWithThePatchAndThePad) {
  // Elastic runs: what the cylinders do is stored (kinetic + elastic, with the patch's ½·K·δ̄² or
  // the pad's U) up to the integrator's error: velocity Verlet's energy error is O(Δt²) and the
  // work is a trapezoid in the force; 1e-3 of the energy put in bounds both (measured 5e-5 on
  // the default scene).
  for (const char* law : {"patch", "pad"}) {
    const auto r = run_bending(beam_scene(std::string("max_angle_deg = 1\nload_contact = ") + law),
                               elastic_binder());
    const double input = r.energy.external_work + r.energy.initial;
    EXPECT_GT(r.energy.external_work, 0.0) << law;
    EXPECT_LT(std::abs(r.energy.balance_residual()), 1e-3 * input) << law;
  }
}

TEST(LoadPoints, SameResultsOnOneAndTwoThreads) {
  // The cylinders' forces are summed in candidate (id) order on one thread, the rest of the step
  // is thread-count independent (test_robustness.cpp): bitwise equal results, through yielding.
  // Chunks of 64 automata give 27 chunks, enough for the sweep to use two threads.
  const std::string scene = beam_scene("max_angle_deg = 0.5", true, true);
  const auto one = run_bending(scene, test_support::law_of(test_support::nicr()), 200, 1, 64);
  const auto two = run_bending(scene, test_support::law_of(test_support::nicr()), 200, 2, 64);
  EXPECT_EQ(one.ux, two.ux);
  EXPECT_EQ(one.vy, two.vy);
  EXPECT_EQ(one.results.dump(), two.results.dump());
}

}  // namespace
