// The time step's stability limit and the scenes the solver refuses (docs/theory/integration.md
// §2): the spin mode's limit against its closed form for every Poisson's ratio and automaton size,
// a free lattice stable at the accepted step and unstable just below the limit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cermet/io/errors.hpp"
#include "cermet/mca/stability.hpp"
#include "mca_test_support.hpp"

using namespace cermet::mca;
using cermet::scene::PlaneModel;

namespace {

/// The spin mode's limit of one material: the uniform rotation of interior automata has
/// ω² = 6·G·S·d/J = 28.8·G/(ρ·d²) (S = d/√3, J = (5/36)·ρ·(√3/2)·d⁴ per thickness), so
/// ω·Δt = 2 at k = (2/√28.8)·c_P/c_S, c_P/c_S = √(2(1 − ν)/(1 − 2ν)) (c_P the 3D P-wave speed
/// the time step takes).
double closed_form_limit(double nu) {
  return 2.0 / std::sqrt(28.8) * std::sqrt(2.0 * (1.0 - nu) / (1.0 - 2.0 * nu));
}

Model free_block(double E, double nu, double rho, PlaneModel plane, double d = 0.3e-6,
                 double size = 12e-6) {
  return test_support::block(
      size, 0.5 * size, d, test_support::law_of(test_support::elastic_material(E, nu, rho)), plane);
}

/// Largest |E − E0|/E0 of a free block released from a grid-scale random velocity and spin field
/// (the worst case of test_energy.cpp) over `steps`; throws io::NumericalError on a blow-up.
double released_fluctuation(Model m, double k, long steps) {
  SolverSettings st;
  st.effects.plasticity = st.effects.fracture = st.effects.contact = false;
  st.time_step_safety = k;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> v(0.0, 0.5);
  const double half = 0.5 * m.geometry().size_m;
  for (std::size_t i = 0; i < m.automata.size(); ++i) {
    m.automata.vx[i] = v(rng);
    m.automata.vy[i] = v(rng);
    m.automata.omega[i] = v(rng) / half;  // contact-point speed of the same order
  }
  Solver s(m, st);
  return test_support::max_relative_energy_drift(s, steps);
}

TEST(Stability, SpinLimitIsItsClosedFormForEveryPoissonRatioAndSize) {
  // The bound the solver computes (row sums of the spin stiffness over the lattice) against the
  // closed form: equal to round-off (1e-12) — an interior automaton of one material attains it —
  // for ν across the accepted range, and the same at every automaton size (k is dimensionless).
  for (double nu : {-0.5, 0.0, 0.19, 0.3, 0.45, 0.49}) {
    const Model m = free_block(210e9, nu, 8400, PlaneModel::PlaneStress);
    EXPECT_NEAR(rotational_limit_safety(m), closed_form_limit(nu), 1e-12 * closed_form_limit(nu))
        << nu;
  }
  for (double d : {0.1e-6, 1e-6}) {
    const Model m = free_block(450e9, 0.19, 4920, PlaneModel::PlaneStrain, d, 60 * d);
    EXPECT_NEAR(rotational_limit_safety(m), closed_form_limit(0.19), 1e-12) << d;
  }
  // TiC (ν = 0.19) is the lowest of the two phases: 0.602, accepted 0.542; NiCr 0.697 → 0.627.
  EXPECT_NEAR(accepted_safety(free_block(450e9, 0.19, 4920, PlaneModel::PlaneStress)),
              kStabilityMargin * 0.6024, 1e-4);
  // Beyond ν ≈ 0.44 the margin puts k above kMaxSafety, which caps it.
  EXPECT_EQ(accepted_safety(free_block(210e9, 0.49, 8400, PlaneModel::PlaneStress)), kMaxSafety);
}

// The limit is real and the margin is kept: at the accepted k (0.9 of the limit) the worst-case
// field stays bounded; at 0.995 of it the same field blows up (the instability was measured at
// 0.976–0.981 of the limit for ν from −0.5 to 0.45, plane stress and strain — where Verlet's
// energy error of the fastest mode diverges). NiCr, TiC and a ν = 0 material, and NiCr at
// d = 0.1 μm (the size at which k = 0.64 blew up at step 46 with TiC).
TEST(Stability, FreeLatticeIsStableAtTheAcceptedStepAndNotAtTheLimit) {
  struct Case {
    double E, nu, rho;
    PlaneModel plane;
    double d;
  };
  for (const Case& c : {Case{210e9, 0.30, 8400, PlaneModel::PlaneStress, 0.3e-6},
                        Case{450e9, 0.19, 4920, PlaneModel::PlaneStress, 0.3e-6},
                        Case{210e9, 0.0, 8400, PlaneModel::PlaneStress, 0.3e-6},
                        Case{210e9, 0.30, 8400, PlaneModel::PlaneStrain, 0.3e-6},
                        Case{450e9, 0.19, 4920, PlaneModel::PlaneStress, 0.1e-6}}) {
    const Model m = free_block(c.E, c.nu, c.rho, c.plane, c.d, 40 * c.d);
    const double limit = rotational_limit_safety(m);
    // Bounded Verlet error at 0.9 of the limit: the fastest mode's share of the field's energy
    // is amplified by 1/(1 − (ω·Δt/2)²) = 5.3 at ω·Δt = 1.8; measured 0.26–0.27 for this field
    // (all of its energy at the grid scale), 0.5 leaves room for the seed, not for growth.
    double fluctuation = 1;
    EXPECT_NO_THROW(fluctuation = released_fluctuation(m, kStabilityMargin * limit, 5000))
        << c.nu << " " << c.d;
    EXPECT_LT(fluctuation, 0.5) << c.nu << " " << c.d;
    RecordProperty("fluctuation_nu" + std::to_string(c.nu) + "_d" + std::to_string(c.d * 1e6) +
                       (c.plane == PlaneModel::PlaneStrain ? "_strain" : "_stress"),
                   std::to_string(fluctuation));
    EXPECT_THROW(released_fluctuation(m, 0.995 * limit, 5000), cermet::io::NumericalError)
        << c.nu << " " << c.d;
  }
}

TEST(Stability, SolverRefusesASafetyFactorAboveTheSpinLimit) {
  Model m = free_block(450e9, 0.19, 4920, PlaneModel::PlaneStress, 0.3e-6, 3e-6);
  SolverSettings st;
  st.time_step_safety = 0.61;  // above TiC's 0.602, below the 0.65 accepted before
  EXPECT_THROW(Solver(m, st), cermet::io::NumericalError);
  st.time_step_safety = 0.60;
  EXPECT_NO_THROW(Solver(m, st));
  // The scene's check keeps the margin, as an input error naming the key.
  try {
    check_time_step_safety(m, 0.55, "test.ini:3");
    FAIL() << "0.55 accepted";
  } catch (const cermet::io::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("test.ini:3"), std::string::npos) << what;
    EXPECT_NE(what.find("mca.time_step_safety"), std::string::npos) << what;
    EXPECT_NE(what.find("0.5422"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(check_time_step_safety(m, 0.54, "test.ini:3"));
}

TEST(Stability, NearIncompressiblePlaneStrainIsRefusedWithItsReason) {
  auto law = test_support::law_of(test_support::elastic_material(210e9, 0.49, 8400));
  try {
    check_plane_strain_poisson(law, PlaneModel::PlaneStrain, "binder.ini", "ceramic.ini");
    FAIL() << "0.49 accepted";
  } catch (const cermet::io::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("binder.ini: material.poisson_ratio: 0.49"), std::string::npos) << what;
    EXPECT_NE(what.find("near-incompressible"), std::string::npos) << what;
    EXPECT_NE(what.find("0.35"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(check_plane_strain_poisson(law, PlaneModel::PlaneStress, "b", "c"));
  law.binder.poisson_ratio = kMaxPlaneStrainPoisson;
  EXPECT_NO_THROW(check_plane_strain_poisson(law, PlaneModel::PlaneStrain, "b", "c"));
  law.ceramic.poisson_ratio = 0.499;
  EXPECT_THROW(check_plane_strain_poisson(law, PlaneModel::PlaneStrain, "b", "ceramic.ini"),
               cermet::io::InputError);
}

}  // namespace
