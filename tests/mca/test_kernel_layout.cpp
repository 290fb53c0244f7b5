// The direction-major lattice layout and its unit-stride kernels (docs/theory/kernel-layout.md):
// the pair order, the slot order, the runs, and that the vectorised loops give bitwise the
// numbers of their scalar remainder.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cermet/mca/uniaxial.hpp"
#include "mca_test_support.hpp"
#include "stages/lattice_runs.hpp"

using namespace cermet::mca;
using cermet::scene::PlaneModel;
namespace mx = cermet::mixture;

namespace {

int row_of(const Model& m, std::uint32_t i) {
  return int(
      std::lround((m.automata.ref_y[i] - m.lattice.y0_m) / m.lattice.geometry.row_spacing_m()));
}

/// 0 right, 1 up-left, 2 up-right: from the reference positions, not from the builder's rule.
int direction_of(const Model& m, std::size_t k) {
  const auto& a = m.automata;
  const double dx = a.ref_x[m.pairs.j[k]] - a.ref_x[m.pairs.i[k]];
  const double dy = a.ref_y[m.pairs.j[k]] - a.ref_y[m.pairs.i[k]];
  if (std::abs(dy) < 1e-3 * m.lattice.geometry.size_m) return 0;
  return dx < 0 ? 1 : 2;
}

Model tic_block(double d = 0.3e-6) {
  return test_support::block(12e-6, 6e-6, d,
                             test_support::law_of(test_support::nicr(), test_support::tic()),
                             PlaneModel::PlaneStress, true);
}

}  // namespace

TEST(KernelLayout, PairsAreStoredRowByRowDirectionByDirection) {
  const Model m = tic_block();
  const auto& p = m.pairs;
  ASSERT_GT(p.size(), 1000u);
  for (std::size_t k = 1; k < p.size(); ++k) {
    const int r0 = row_of(m, p.i[k - 1]), r1 = row_of(m, p.i[k]);
    ASSERT_LE(r0, r1) << "pair " << k;
    if (r0 == r1) {
      const int d0 = direction_of(m, k - 1), d1 = direction_of(m, k);
      ASSERT_LE(d0, d1) << "pair " << k;
      if (d0 == d1) {
        ASSERT_LT(p.i[k - 1], p.i[k]) << "pair " << k;
      }
    }
  }
}

TEST(KernelLayout, SlotsAreInTheOrderOfTheNeighbourId) {
  // The gathers sum an automaton's faces in slot order: by neighbour id, as the (i, j)-sorted
  // layout before it gave, whatever the storage order.
  const Model m = tic_block();
  const auto& a = m.automata;
  for (std::size_t id = 0; id < a.size(); ++id) {
    std::int64_t previous = -1;
    for (std::uint32_t s = a.slot_begin[id]; s < a.slot_begin[id + 1]; ++s) {
      const std::uint32_t k = a.slots[s] & kSlotIndexMask;
      const std::int64_t other = (a.slots[s] & kSlotIsJ) ? m.pairs.i[k] : m.pairs.j[k];
      ASSERT_LT(previous, other) << "automaton " << id;
      previous = other;
    }
  }
}

TEST(KernelLayout, AFullRectangleHasOneRunPerRowAndDirection) {
  // Without void sites each (row, direction) block is one run, so the kernels loop with unit
  // stride over whole rows: right pairs in every row, up pairs in all but the top row.
  const Model m = tic_block();
  const int rows = m.lattice.rows;
  const auto runs = stages::pair_runs(m.pairs, 0, m.pairs.size());
  EXPECT_EQ(runs.size(), std::size_t(3 * rows - 2));
  // Face runs: the interior automata of a row share one face pattern; the first and last of a
  // row, and the bottom and top rows, have their own. At most a handful of runs per row.
  const auto faces = stages::face_runs(m.automata, 0, m.automata.size());
  EXPECT_LE(faces.size(), std::size_t(5 * rows));
  std::size_t longest = 0;
  for (const auto& f : faces) longest = std::max<std::size_t>(longest, f.length);
  EXPECT_GE(longest, std::size_t(m.lattice.columns - 3));
}

namespace {

Model pulled(const mx::Material& material, bool ceramic, double speed, long steps,
             std::size_t max_run_length, int threads = 1) {
  Model m =
      test_support::block(12e-6, 6e-6, 0.3e-6, test_support::law_of(test_support::nicr(), material),
                          PlaneModel::PlaneStress, ceramic);
  attach_uniaxial_grips(m, {0.3e-6, speed, true});
  SolverSettings st;
  st.threads = threads;
  st.min_chunk_automata = 48;  // rows of 41 automata: many chunks, runs cut at their rows
  st.max_run_length = max_run_length;
  Solver s(m, st);
  s.run_steps(steps);
  return m;
}

}  // namespace

TEST(KernelLayout, VectorLoopsEqualTheirScalarRemainderThroughFracture) {
  // Runs of length one send every pair and automaton through the loops' scalar remainder; the
  // vector body must give the same bits (element-wise IEEE arithmetic), through breaks,
  // contacts and fragments of a shattered TiC block.
  const Model vector = pulled(test_support::tic(), true, 10.0, 2500, std::size_t(-1));
  const Model scalar = pulled(test_support::tic(), true, 10.0, 2500, 1);
  long broken = 0;
  for (auto s : vector.pairs.state) broken += s != 0;
  EXPECT_GT(broken, 100);  // the run reaches the regime it is about
  test_support::expect_same_state(vector, scalar);
}

TEST(KernelLayout, VectorLoopsEqualTheirScalarRemainderThroughPlasticFlow) {
  // A NiCr block pulled far beyond yield: the J2 return, its side corrections and ultimate-strain
  // failures, with vector runs, scalar runs and two threads.
  const Model vector = pulled(test_support::nicr(), false, 40.0, 6000, std::size_t(-1));
  const Model scalar = pulled(test_support::nicr(), false, 40.0, 6000, 1);
  const Model two = pulled(test_support::nicr(), false, 40.0, 6000, std::size_t(-1), 2);
  double max_ep = 0;
  for (double e : vector.automata.eq_plastic_strain) max_ep = std::max(max_ep, e);
  EXPECT_GT(max_ep, 0.01);  // plastic flow well past yield (ε_y ≈ 0.0017)
  test_support::expect_same_state(vector, scalar);
  test_support::expect_same_state(vector, two);
}

// The fused sweep sums each automaton's lattice forces one chunk behind the bond stage; a pair
// whose force changes after the sweep (a deferred surface bond that breaks in the patch-fit test,
// the bonds of an automaton beyond its ultimate strain) must have its automata summed again, or
// they kick with the broken bond's last force for a step. After every step with a new break of a
// beam bent through fracture (and every 50th), each automaton away from the cylinders must hold
// exactly the slot-order sum of its pairs' forces plus its contacts' (the same additions in the
// same order, so bitwise: the face runs' absent slots add +0). A missed re-gather leaves a whole
// bond force, ~σ·S, in the sum.
struct GatherCheck {
  long steps = 0, mismatches = 0;
  std::size_t breaks = 0, ultimate_strain_breaks = 0, checked_breaks = 0;
};
GatherCheck gather_through_fracture(const std::string& ini) {
  test_support::SceneRun run(test_support::scene_from_ini(ini));
  const Model& m = *run.model;
  const auto& a = m.automata;
  const auto& p = m.pairs;
  const auto& ct = m.contacts;
  const double d = m.geometry().size_m;
  std::vector<std::uint8_t> near_cylinder(a.size(), 0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (const auto& c : m.cylinders)
      if (std::hypot(a.ref_x[i] - c.centre_x_m, a.ref_y[i] - c.centre_y_m) <
          c.radius_m + c.patch_half_width_m + 6 * d)
        near_cylinder[i] = 1;
  GatherCheck out;
  while (!run.scenario->finished(*run.solver)) {
    const std::size_t before = run.solver->breaks().size();
    run.solver->run_steps(1);
    ++out.steps;
    if (out.steps % 20 == 0) run.scenario->observe(*run.solver);
    if (run.solver->breaks().size() == before && out.steps % 50 != 0) continue;
    out.checked_breaks += run.solver->breaks().size() - before;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (near_cylinder[i]) continue;
      double fx = 0, fy = 0;
      for (std::uint32_t s = a.slot_begin[i]; s < a.slot_begin[i + 1]; ++s) {
        const std::uint32_t k = a.slots[s] & kSlotIndexMask;
        const double sign = (a.slots[s] & kSlotIsJ) ? -1.0 : 1.0;
        fx += sign * p.fx[k];
        fy += sign * p.fy[k];
      }
      if (!ct.slot_begin.empty())
        for (std::uint32_t s = ct.slot_begin[i]; s < ct.slot_begin[i + 1]; ++s) {
          const std::uint32_t c = ct.slots[s] & kSlotIndexMask;
          const double sign = (ct.slots[s] & kSlotIsJ) ? -1.0 : 1.0;
          fx += sign * ct.fx[c];
          fy += sign * ct.fy[c];
        }
      if (fx != a.fx[i] || fy != a.fy[i]) ++out.mismatches;
    }
  }
  out.breaks = run.solver->breaks().size();
  for (const auto& b : run.solver->breaks())
    out.ultimate_strain_breaks +=
        b.cause == BreakCause::UltimateStrain && !near_cylinder[b.i] && !near_cylinder[b.j];
  std::printf(
      "steps %ld, breaks %zu (ultimate strain, checked %zu), mismatched automaton-steps %ld\n",
      out.steps, out.breaks, out.ultimate_strain_breaks, out.mismatches);
  return out;
}

TEST(KernelLayout, EveryAutomatonKicksWithTheForcesOfItsPairsAfterADeferredBreak) {
  // The composite beam bent with the patch fit: its first bonds break at the tension face, in the
  // deferred test.
  const GatherCheck c = gather_through_fracture(
      std::string(test_support::kSmallCompositeBeamScene) + "boundary_stress = patch_fit" +
      test_support::kSmallBeamBendingTo4Deg);
  ASSERT_GT(c.checked_breaks, 5u);  // the beam breaks: the test saw the post-sweep changes
  EXPECT_EQ(c.mismatches, 0);
}

TEST(KernelLayout, EveryAutomatonKicksWithTheForcesOfItsPairsAfterAnUltimateStrainRelease) {
  // The binder bar pulled past its ultimate strain, with fracture on: automata in the neck, far
  // from any cylinder, release their bonds. A NiCr whose ultimate strain (3 %) comes long before
  // its Drucker–Prager strength (5 GPa), so the automata fail first.
  const std::string material = ::testing::TempDir() + "gather_test_NiCr.ini";
  {
    std::ofstream f(material);
    f << "[material]\nname = NiCr_brittle\nE_GPa = 210\npoisson_ratio = 0.30\n"
         "density_kg_per_m3 = 8400\nyield_stress_MPa = 350\ntangent_modulus_GPa = 2.0\n"
         "ultimate_strain = 0.03\ntensile_strength_MPa = 5000\nstrength_ratio = 3\n";
  }
  std::string ini = test_support::kBinderBarScene;
  const std::string off = "fracture = false";
  ini.replace(ini.find(off), off.size(), "fracture = true");
  const GatherCheck c =
      gather_through_fracture(ini + "max_strain = 0.08\n[materials]\nbinder = " + material + "\n");
  ASSERT_GT(c.ultimate_strain_breaks, 0u);
  EXPECT_EQ(c.mismatches, 0);
}
