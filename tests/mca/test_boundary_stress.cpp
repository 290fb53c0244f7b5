// Automaton stresses at a curved free boundary (docs/theory/boundary-stress.md): the first row of
// automata around a traction-free hole against Kirsch's and Lamé's closed forms.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "cermet/mca/boundary_stress.hpp"
#include "cermet/mca/solver.hpp"
#include "hole_problem.hpp"

using namespace cermet::mca;
namespace scene = cermet::scene;
namespace mixture = cermet::mixture;
using cermet::mca::test_support::HoleProblem;

namespace {

/// A map of `top` over `bottom`, the two meeting at y = cut_m (pixels by their centres).
mixture::PhaseMap layered_map(const scene::Specimen& s, double pixel_m, double cut_m,
                              mixture::Phase bottom, double bottom_tic_fraction, mixture::Phase top,
                              double top_tic_fraction) {
  mixture::PhaseMap map = homogeneous_map(s, pixel_m, top, top_tic_fraction);
  for (int iy = 0; iy < map.ny; ++iy)
    for (int ix = 0; ix < map.nx; ++ix)
      if (map.y_centre(iy) < cut_m) {
        map.phase[map.index(ix, iy)] = std::uint8_t(bottom);
        map.tic_fraction[map.index(ix, iy)] = static_cast<float>(bottom_tic_fraction);
      }
  return map;
}

void print(const char* name, int per_radius, const test_support::HoleErrors& e) {
  std::printf(
      "%-24s n/a=%2d first_row=%4d hoop max %.4f rms %.4f | radial max %.4f rms %.4f | rows 1-3 "
      "%.4f %.4f %.4f | interior max %.4f (n=%d) a_eff/a=%.4f\n",
      name, per_radius, e.first_row, e.hoop_max, e.hoop_rms, e.radial_max, e.radial_rms,
      e.row_hoop_max[0], e.row_hoop_max[1], e.row_hoop_max[2], e.interior_max, e.interior,
      e.a_eff_m / 3e-6);
}

test_support::HoleErrors hole(int per_radius, bool kirsch, BoundaryStress method) {
  HoleProblem hp;
  hp.per_radius = per_radius;
  if (kirsch) hp.S2_Pa = 0;  // uniaxial remote tension: σ_θθ(a) from 3·S1 to −S1
  hp.boundary_stress = method;
  return hp.run();
}

/// The patch fit of every first-row automaton applied to the closed-form tensors (1.1) at the
/// automata's centres instead of the lattice's own: the error of the fit's model alone, without
/// the scatter the stepped boundary puts into the rows it reads (boundary-stress.md §5).
test_support::HoleErrors fit_on_closed_form(HoleProblem::Relaxed& x) {
  auto& at = x.model->automata;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const auto p = x.field.stress(x.r[i], x.th[i]);
    const double c = std::cos(x.th[i]), s = std::sin(x.th[i]);
    at.sxx[i] = p.rr * c * c + p.tt * s * s - 2 * p.rt * s * c;
    at.syy[i] = p.rr * s * s + p.tt * c * c + 2 * p.rt * s * c;
    at.sxy[i] = (p.rr - p.tt) * s * c + p.rt * (c * c - s * s);
  }
  std::vector<std::uint8_t> surface(at.size());
  for (std::size_t k = 0; k < at.size(); ++k)
    surface[k] = is_surface_automaton(at, x.model->pairs, k);
  auto sxx = at.sxx, syy = at.syy, sxy = at.sxy;
  for (std::size_t i = 0; i < at.size(); ++i) {
    std::vector<FitWeight> w;
    if (x.row[i] != 1 || !patch_fit_weights(at, x.model->pairs, i, surface.data(), w)) continue;
    const InPlaneStress f = apply_patch_fit(at, w.data(), w.data() + w.size());
    sxx[i] = f.xx, syy[i] = f.yy, sxy[i] = f.xy;
  }
  return HoleProblem::measure(x, sxx, syy, sxy);
}

/// The traction-free radius of the lattice's own field: Lamé's general axisymmetric solution
/// σ_rr = A − B/r², σ_θθ = A + B/r² fitted (least squares) to the automata four or more rows
/// from the hole and two inside b, r0 = √(B/A).
double lame_radius_of_the_lattice(const HoleProblem::Relaxed& x) {
  const auto& at = x.model->automata;
  double n11 = 0, n12 = 0, n22 = 0, b1 = 0, b2 = 0;  // normal equations in (A, B/a²)
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (!((x.row[i] == 0 || x.row[i] >= 4) && x.r[i] < x.b_m - 2 * x.d_m)) continue;
    const auto p = test_support::to_polar(at.sxx[i], at.syy[i], at.sxy[i], x.th[i]);
    const double q = x.a_m * x.a_m / (x.r[i] * x.r[i]);
    for (const auto& [g, v] : {std::pair{-q, p.rr}, std::pair{q, p.tt}}) {
      n11 += 1, n12 += g, n22 += g * g, b1 += v, b2 += g * v;
    }
  }
  const double det = n11 * n22 - n12 * n12;
  const double A = (n22 * b1 - n12 * b2) / det, B = (n11 * b2 - n12 * b1) / det;
  return x.a_m * std::sqrt(B / A);
}

// The reference itself: the closed-form displacement's strains, through Hooke's law, give the
// closed-form stresses (finite differences with h = 1e-4·a: truncation ~1e-8, round-off ~1e-9 of
// the stress scale; 1e-6 leaves room and still catches any wrong coefficient, which is O(1)).
TEST(BoundaryStress, KirschDisplacementMatchesItsStresses) {
  for (auto plane :
       {cermet::scene::PlaneModel::PlaneStress, cermet::scene::PlaneModel::PlaneStrain}) {
    const double E = 210e9, nu = 0.3, G = E / (2 * (1 + nu)), a = 3e-6;
    const bool ps = plane == cermet::scene::PlaneModel::PlaneStress;
    const test_support::KirschField f{a, 10e6, -4e6, G, ps ? (3 - nu) / (1 + nu) : 3 - 4 * nu};
    const double lam = ps ? 2 * G * nu / (1 - nu) : 2 * G * nu / (1 - 2 * nu), h = 1e-4 * a;
    for (double r : {1.0 * a, 1.3 * a, 2.5 * a})
      for (double th : {0.0, 0.4, 1.3, 2.9}) {
        const double x = r * std::cos(th), y = r * std::sin(th);
        const auto px = f.displacement(x + h, y), mx = f.displacement(x - h, y);
        const auto py = f.displacement(x, y + h), my = f.displacement(x, y - h);
        const double exx = (px[0] - mx[0]) / (2 * h), eyy = (py[1] - my[1]) / (2 * h);
        const double exy = 0.5 * ((px[1] - mx[1]) + (py[0] - my[0])) / (2 * h);
        const auto got = test_support::to_polar(2 * G * exx + lam * (exx + eyy),
                                                2 * G * eyy + lam * (exx + eyy), 2 * G * exy, th);
        const auto want = f.stress(r, th);
        EXPECT_NEAR(got.rr, want.rr, 1e-6 * 10e6) << r << " " << th;
        EXPECT_NEAR(got.tt, want.tt, 1e-6 * 10e6) << r << " " << th;
        EXPECT_NEAR(got.rt, want.rt, 1e-6 * 10e6) << r << " " << th;
      }
  }
}

// The table of docs/theory/boundary-stress.md §2 and §5 (CERMET_BOUNDARY_MEASURE=1; ~1 min), and
// the same holes with their centres off the lattice site (other staircases, §5.1).
TEST(BoundaryStress, Measure) {
  if (!std::getenv("CERMET_BOUNDARY_MEASURE")) GTEST_SKIP() << "set CERMET_BOUNDARY_MEASURE";
  const double offsets[][2] = {{0, 0}, {0.25, 0.1}, {0.5, 0.3}, {0.37, 0.77}};
  for (const auto& off : offsets)
    for (int n : {5, 10, 20})
      for (bool kirsch : {false, true})
        for (auto m : {BoundaryStress::FaceCorrected, BoundaryStress::PatchFit}) {
          char label[48];
          std::snprintf(label, sizeof label, "%s/%s@%.2f,%.2f", kirsch ? "kirsch" : "lame",
                        m == BoundaryStress::PatchFit ? "fit" : "face", off[0], off[1]);
          HoleProblem hp;
          hp.per_radius = n;
          if (kirsch) hp.S2_Pa = 0;
          hp.boundary_stress = m;
          hp.centre_offset_x_d = off[0];
          hp.centre_offset_y_d = off[1];
          const auto e = hp.run();
          print(label, n, e);
          if (std::getenv("CERMET_BOUNDARY_DUMP"))
            for (std::size_t k = 0; k < e.links.size(); ++k)
              std::printf("D %s %d %d %.4f %.4f %+.4f\n", label, n, e.links[k], e.r_over_a[k],
                          e.theta[k], e.signed_hoop[k]);
        }
  // The fit's model alone (closed-form tensors as data) and the lattice's traction-free radius.
  for (int n : {5, 10, 20})
    for (bool kirsch : {false, true}) {
      HoleProblem hp;
      hp.per_radius = n;
      if (kirsch) hp.S2_Pa = 0;
      auto x = hp.relax();
      if (!kirsch)
        std::printf("lame n/a=%2d lattice traction-free radius (r0 - a_eff)/d = %.3f\n", n,
                    (lame_radius_of_the_lattice(x) - x.field.a_m) / x.d_m);
      print(kirsch ? "kirsch/fit-cf" : "lame/fit-cf", n, fit_on_closed_form(x));
    }
}

/// The patch fit at i with the automata's current tensors (as the solver applies it).
bool fit_at(const Model& m, std::size_t i, InPlaneStress& out) {
  const auto& a = m.automata;
  std::vector<std::uint8_t> surface(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) surface[k] = is_surface_automaton(a, m.pairs, k);
  std::vector<FitWeight> w;
  if (!patch_fit_weights(a, m.pairs, i, surface.data(), w)) return false;
  out = apply_patch_fit(a, w.data(), w.data() + w.size());
  return true;
}

// The patch fit is exact for a linear stress field in equilibrium (div σ = 0, every linear field a
// body without body forces carries): interior tensors set to σ(x) at their centres give every
// surface automaton σ at its centre (round-off: 1e-10 of the scale). The hole's first row and the
// plate's rim are all fitted: none is rejected by the amplification guard.
TEST(BoundaryStress, PatchFitIsExactForALinearField) {
  HoleProblem hp;
  hp.per_radius = 6;
  hp.relax_transits = 0;
  const auto x = hp.relax();
  Model& m = *x.model;
  auto& a = m.automata;
  const auto field = [](double px, double py) {
    // ∂σ_xx/∂x + ∂σ_xy/∂y = 2e11 − 2e11 = 0, ∂σ_xy/∂x + ∂σ_yy/∂y = −1.5e11 + 1.5e11 = 0
    return InPlaneStress{3e6 + 2e11 * px - 1e11 * py, -1e6 + 0.5e11 * px + 1.5e11 * py,
                         2e6 - 1.5e11 * px - 2e11 * py};
  };
  for (std::size_t i = 0; i < a.size(); ++i) {
    const InPlaneStress s = field(a.ref_x[i] + a.ux[i], a.ref_y[i] + a.uy[i]);
    a.sxx[i] = s.xx, a.syy[i] = s.yy, a.sxy[i] = s.xy;
  }
  int surface = 0, fitted = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!is_surface_automaton(a, m.pairs, i)) continue;
    ++surface;
    const InPlaneStress want = field(a.ref_x[i] + a.ux[i], a.ref_y[i] + a.uy[i]);
    InPlaneStress got;
    if (!fit_at(m, i, got)) continue;
    ++fitted;
    const double scale = 1e7;
    EXPECT_NEAR(got.xx, want.xx, 1e-10 * scale) << i;
    EXPECT_NEAR(got.yy, want.yy, 1e-10 * scale) << i;
    EXPECT_NEAR(got.xy, want.xy, 1e-10 * scale) << i;
  }
  EXPECT_EQ(fitted, surface);
  EXPECT_GT(fitted, 60);  // the hole's first row (~40) and the plate's rim
}

// The amplification guard: a surface automaton whose interior neighbours of its material are few
// and nearly in line (here: a binder automaton in a one-row binder strip between TiC) gets no
// fit, and keeps its face-corrected tensor, instead of extrapolating noise (such patches gave
// fits of 10^3 times the stress in the bending scene before the guard).
TEST(BoundaryStress, PatchFitRefusesAPatchThatDoesNotPinTheField) {
  const double d = 0.3e-6, W = 6e-6, H = 3e-6;
  scene::Specimen s;
  s.width_m = W;
  s.height_m = H;
  const HexLattice lattice = HexLattice::fill_rectangle(W, H, d);
  const double row = lattice.geometry.row_spacing_m();
  // Binder rows 0 and 1, TiC above: the binder's surface row has one interior row behind it.
  const double cut = lattice.y0_m + 1.5 * row;
  const mixture::PhaseMap map =
      layered_map(s, d / 8, cut, mixture::Phase::Binder, 0.0, mixture::Phase::TiC, 1.0);
  ModelOptions mo;
  mo.automaton_size_m = d;
  Model m =
      build_model(map, test_support::law_of(test_support::elastic_material(210e9, 0.3)), s, mo);
  const auto& a = m.automata;
  int bottom = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.ref_y[i] > lattice.y0_m + 0.5 * row || !is_surface_automaton(a, m.pairs, i)) continue;
    ++bottom;
    InPlaneStress got;
    EXPECT_FALSE(fit_at(m, i, got)) << i;
  }
  EXPECT_GT(bottom, 15);
}

// The fit stays inside one material: a three-row TiC skin on a NiCr block, stretched along the
// skin (iso-strain, σ_xx = E·ε in each phase: σ_xx jumps by E_TiC/E_NiCr = 2.1 at the interface).
// Every surface automaton must read its own phase's stress to round-off (1e-10): the skin's
// two-link patches reach the binder, and a fit that used it would mix the two.
TEST(BoundaryStress, PatchFitStaysInsideOneMaterial) {
  const double d = 0.3e-6, W = 6e-6, H = 3e-6;
  scene::Specimen s;
  s.width_m = W;
  s.height_m = H;
  const HexLattice lattice = HexLattice::fill_rectangle(W, H, d);
  const double row = lattice.geometry.row_spacing_m();
  const double cut = lattice.y0_m + 2.5 * row;  // rows 0, 1, 2: TiC
  const mixture::PhaseMap map =
      layered_map(s, d / 8, cut, mixture::Phase::TiC, 1.0, mixture::Phase::Binder, 0.0);
  ModelOptions mo;
  mo.automaton_size_m = d;
  const mixture::Material binder = test_support::elastic_material(210e9, 0.3);
  const mixture::Material tic = test_support::elastic_material(450e9, 0.19);
  Model m = build_model(map, test_support::law_of(binder, tic), s, mo);
  auto& a = m.automata;
  const double eps = 1e-4;
  const auto stress_of = [&](std::size_t i) {  // σ_xx of the automaton's phase
    return a.ref_y[i] < cut ? 450e9 * eps : 210e9 * eps;
  };
  for (std::size_t i = 0; i < a.size(); ++i) a.sxx[i] = stress_of(i), a.syy[i] = a.sxy[i] = 0;
  int skin = 0, fitted = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!is_surface_automaton(a, m.pairs, i)) continue;
    InPlaneStress got;
    if (!fit_at(m, i, got)) continue;
    ++fitted;
    skin += a.ref_y[i] < cut;
    EXPECT_NEAR(got.xx, stress_of(i), 1e-10 * 450e9 * eps) << i;
    EXPECT_NEAR(got.yy, 0.0, 1e-10 * 450e9 * eps) << i;
    EXPECT_NEAR(got.xy, 0.0, 1e-10 * 450e9 * eps) << i;
  }
  EXPECT_GT(skin, 10);  // the skin's two rows do determine a linear field
  EXPECT_GT(fitted, 40);
}

// The first row around the hole at ten automata per radius, against Kirsch (uniaxial) and Lamé.
// Face-corrected: hoop errors up to 33 % (Kirsch) and 41 % (Lamé) of the peak hoop stress,
// measured; the patch fit: max 11.4 % / 9.1 %, RMS 4.6 % / 5.6 %, traction residual RMS 1.9 % /
// 2.9 %. The bounds are the measured values plus about one point (the lattice and the fit are
// deterministic; the margin covers compiler contraction differences, 1e-3 at most, and keeps the
// test from pinning the last digit). They stay above the 5 % asked of the worst automaton: the
// linear model's own extrapolation error (11.2 % Kirsch, 6.1 % Lamé with closed-form data,
// PatchFitModelErrorOnTheClosedForm) plus the scatter of the rows behind the first, 4–8 % off the
// smooth-hole field (docs/theory/boundary-stress.md §3, §5.1). The hole is centred on a lattice
// site, the most favourable staircase measured: off-centre holes read 19–20 % (Lamé) and 15–17 %
// (Kirsch) with the fit at n = 10 (the @x,y lines of Measure).
TEST(BoundaryStress, FirstRowAtTenPerRadius) {
  const auto kf = hole(10, true, BoundaryStress::FaceCorrected);
  const auto kp = hole(10, true, BoundaryStress::PatchFit);
  const auto lf = hole(10, false, BoundaryStress::FaceCorrected);
  const auto lp = hole(10, false, BoundaryStress::PatchFit);
  print("kirsch/face", 10, kf);
  print("kirsch/fit", 10, kp);
  print("lame/face", 10, lf);
  print("lame/fit", 10, lp);
  EXPECT_GT(kf.hoop_max, 0.30);  // the defect the fit removes is there
  EXPECT_GT(lf.hoop_max, 0.35);
  EXPECT_LT(kp.hoop_max, 0.125);
  EXPECT_LT(kp.hoop_rms, 0.055);
  EXPECT_LT(lp.hoop_max, 0.10);
  EXPECT_LT(lp.hoop_rms, 0.065);
  EXPECT_LT(kp.radial_rms, 0.03);  // traction residual σ_rr, σ_rθ
  EXPECT_LT(lp.radial_rms, 0.04);
  // Interior automata are the solver's own: the fit leaves them alone.
  EXPECT_EQ(kp.interior_max, kf.interior_max);
  EXPECT_EQ(lp.interior_max, lf.interior_max);
}

// Refinement: 5 → 20 automata per radius. Face-corrected, the first row does not converge (RMS
// 14 %, 10 %, 10 % for Kirsch, measured); the patch fit roughly halves its RMS from 5 to 10 and
// lowers it further at 20 (10.3 %, 4.6 %, 3.5 % Kirsch), below the face-corrected one at each.
TEST(BoundaryStress, FirstRowUnderRefinement) {
  double previous = 1.0;
  for (int n : {5, 10, 20}) {
    const auto face = hole(n, true, BoundaryStress::FaceCorrected);
    const auto fit = hole(n, true, BoundaryStress::PatchFit);
    print("kirsch/face", n, face);
    print("kirsch/fit", n, fit);
    EXPECT_LT(fit.hoop_rms, 0.8 * face.hoop_rms) << n;
    EXPECT_LT(fit.hoop_rms, previous) << n;  // decreasing with refinement
    previous = fit.hoop_rms;
  }
  EXPECT_LT(previous, 0.04);
}

// The reference checked against the lattice: the field the lattice carries four or more rows from
// the hole is Lamé's with a traction-free radius r0 a quarter spacing beyond the area-equivalent
// a_eff of (1.1) — the stepped boundary's protruding corners carry less than their share
// (§3), so the lattice's hole acts slightly wider. Measured (r0 − a_eff)/d = 0.25, 0.24, 0.29 at
// n = 5, 10, 20; the bounds 0.15–0.35 at n = 10 leave room for the fit's scatter (its residual
// is 3 % of 2P) and fail if the lattice's hole acted as its area (0) or as the centres of its
// first row (≈ 0.5). The difference is small against the first row's errors: σ_θθ at r ≈ 1.05a
// of the two Lamé fields differs by 1.4 % of 2P (docs/theory/boundary-stress.md §5).
TEST(BoundaryStress, LatticeHoleActsAQuarterSpacingWiderThanItsArea) {
  HoleProblem hp;
  hp.per_radius = 10;
  const auto x = hp.relax();
  const double shift = (lame_radius_of_the_lattice(x) - x.field.a_m) / x.d_m;
  std::printf("(r0 - a_eff)/d = %.3f\n", shift);
  EXPECT_GT(shift, 0.15);
  EXPECT_LT(shift, 0.35);
}

// The fit's own model error, without the lattice's scatter: the closed-form tensors (1.1) at
// every automaton's centre as data. The equilibrated linear fit extrapolates a field with the
// curvature of a²/r² and a⁴/r⁴ over one row: measured 6.1 % (Lamé) and 11.2 % (Kirsch) at n = 10
// — the Kirsch error of the fit on the lattice's own tensors (11.4 %) is this model error, not
// the data's. The bounds are the measured values plus about one point (deterministic; the margin
// keeps the test off the last digit); it fails if a richer model replaces (4.1) without this
// number being updated in boundary-stress.md §5.
TEST(BoundaryStress, PatchFitModelErrorOnTheClosedForm) {
  for (bool kirsch : {false, true}) {
    HoleProblem hp;
    hp.per_radius = 10;
    hp.relax_transits = 0;  // the tensors are replaced by the closed form: no need to relax
    if (kirsch) hp.S2_Pa = 0;
    auto x = hp.relax();
    const auto e = fit_on_closed_form(x);
    print(kirsch ? "kirsch/fit-cf" : "lame/fit-cf", 10, e);
    EXPECT_GT(e.hoop_max, kirsch ? 0.10 : 0.05);
    EXPECT_LT(e.hoop_max, kirsch ? 0.125 : 0.07);
  }
}

// The energy ledger with the patch fit: the dynamics are those of the face-corrected tensors (the
// forces and the return map never read the fitted ones), only which bonds break and when changes.
// A small elastic-plastic beam bent until bonds break, with the bound of the dissipation test
// (Dissipation.NonNegativeAndNonDecreasingInBending): automata with a missing face over-state their
// plastic release by up to 1/6, the interior by up to 3 % the other way, so
// |residual| ≤ (share/6 + 3 %)·W_p, the share counted at the end over the automata with a missing
// face, crack faces included (the patch fit starts the crack earlier: 18 breaks against 3, and the
// crack's plastic zone sits at its faces); fracture is booked by the released bond energies.
struct LedgerRun {
  EnergyLedger e;
  double face_share = 0;
  std::size_t breaks = 0, surface_breaks = 0;  ///< all, and those at an automaton with a free face
};
LedgerRun bend_small_beam(const char* boundary_stress) {
  std::string ini = std::string(test_support::kSmallCompositeBeamScene) + "boundary_stress = ";
  ini += boundary_stress;
  ini += test_support::kSmallBeamBendingTo4Deg;
  test_support::SceneRun run(test_support::scene_from_ini(ini));
  while (!run.scenario->finished(*run.solver)) {
    run.solver->run_steps(20);
    run.scenario->observe(*run.solver);
  }
  LedgerRun out;
  out.e = run.solver->update_energy();
  out.breaks = run.solver->breaks().size();
  const auto& a = run.model->automata;
  for (const auto& b : run.solver->breaks())
    out.surface_breaks += a.slot_begin[b.i + 1] - a.slot_begin[b.i] < 6 ||
                          a.slot_begin[b.j + 1] - a.slot_begin[b.j] < 6;
  double w_face = 0;
  // Automata with a missing face at the end: the specimen's edges and the crack's faces (the
  // crack's plastic zone dissipates at its faces too).
  for (std::size_t i = 0; i < a.size(); ++i)
    if (test_support::linked_count(*run.model, i) < 6) w_face += a.plastic_work[i];
  out.face_share = w_face / out.e.plastic;
  return out;
}

TEST(BoundaryStress, EnergyBalanceWithThePatchFit) {
  const LedgerRun face = bend_small_beam("face_corrected");
  const LedgerRun fit = bend_small_beam("patch_fit");
  std::printf("face share %.3f / %.3f\n", face.face_share, fit.face_share);
  std::printf("face_corrected: breaks %zu (surface %zu) residual/W_ext %.4f bound/W_ext %.4f\n",
              face.breaks, face.surface_breaks, face.e.balance_residual() / face.e.external_work,
              (face.face_share / 6 + 0.03) * face.e.plastic / face.e.external_work);
  std::printf("patch_fit:      breaks %zu (surface %zu) residual/W_ext %.4f bound/W_ext %.4f\n",
              fit.breaks, fit.surface_breaks, fit.e.balance_residual() / fit.e.external_work,
              (fit.face_share / 6 + 0.03) * fit.e.plastic / fit.e.external_work);
  EXPECT_GT(fit.surface_breaks, 0u);  // bonds at the free edge: the deferred fracture test ran
  EXPECT_LT(std::abs(fit.e.balance_residual()), (fit.face_share / 6.0 + 0.03) * fit.e.plastic);
  EXPECT_LT(std::abs(face.e.balance_residual()), (face.face_share / 6.0 + 0.03) * face.e.plastic);
}

}  // namespace
