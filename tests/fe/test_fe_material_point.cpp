// The FE material point (fe_verify/include/cermet/fe/material_point.hpp): the stress update built
// on the shared J2 return map and its consistent tangent. The tangent is what makes Newton
// quadratic, so it is checked against central finite differences of the update itself.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/materials.hpp"
#include "cermet/fe/material_point.hpp"
#include "cermet/mixture/material.hpp"

using namespace cermet;
using fe::Mandel4;
using scene::PlaneModel;

namespace {

using test_materials::nicr;

/// Largest |C_alg − C_fd| relative to the largest entry of C_alg.
double tangent_error(const fe::PointMaterial& m, PlaneModel plane, const Mandel4& strain,
                     const fe::PointState& history) {
  const auto r = fe::update_point(m, plane, strain, history);
  double worst = 0, scale = 0;
  const double h = 1e-8;
  const int n = plane == PlaneModel::PlaneStrain ? 4 : 4;
  for (int j = 0; j < n; ++j) {
    if (plane == PlaneModel::PlaneStress && j == 2) continue;  // ε_zz is not an input
    Mandel4 a = strain, b = strain;
    a[j] += h;
    b[j] -= h;
    const auto ra = fe::update_point(m, plane, a, history);
    const auto rb = fe::update_point(m, plane, b, history);
    for (int i = 0; i < 4; ++i) {
      const double fd = (ra.stress[i] - rb.stress[i]) / (2 * h);
      worst = std::max(worst, std::abs(fd - r.tangent[i][j]));
      scale = std::max(scale, std::abs(r.tangent[i][j]));
    }
  }
  return worst / scale;
}

}  // namespace

TEST(FeMaterialPoint, ConsistentTangentMatchesFiniteDifferences3D) {
  const auto m = fe::point_material(nicr(), true);
  fe::PointState history;
  history.eq_plastic_strain = 0.002;
  history.plastic_strain = {0.001, -0.0005, -0.0005, 0.0003};
  const Mandel4 strain = {0.006, -0.001, 0.0004, 0.004};  // well beyond yield
  ASSERT_TRUE(fe::update_point(m, PlaneModel::PlaneStrain, strain, history).yielded);
  // Central differences with h = 1e-8 on strains ~1e-3: truncation and round-off ~1e-6.
  EXPECT_LT(tangent_error(m, PlaneModel::PlaneStrain, strain, history), 1e-5);
}

TEST(FeMaterialPoint, ConsistentTangentMatchesFiniteDifferencesPlaneStress) {
  const auto m = fe::point_material(nicr(), true);
  fe::PointState history;
  history.eq_plastic_strain = 0.001;
  history.plastic_strain = {0.0008, -0.0004, -0.0004, 0.0002};
  const Mandel4 strain = {0.005, 0.0015, 0.0, -0.003};
  ASSERT_TRUE(fe::update_point(m, PlaneModel::PlaneStress, strain, history).yielded);
  // The plane-stress return solves Δλ to ~1e-14, so the differences are as clean as in 3D.
  EXPECT_LT(tangent_error(m, PlaneModel::PlaneStress, strain, history), 1e-5);
}

TEST(FeMaterialPoint, ElasticTangentIsHooke) {
  const auto m = fe::point_material(nicr(), true);
  const Mandel4 strain = {1e-4, -2e-5, 0.0, 3e-5};
  for (auto plane : {PlaneModel::PlaneStrain, PlaneModel::PlaneStress}) {
    const auto r = fe::update_point(m, plane, strain, {});
    EXPECT_FALSE(r.yielded);
    EXPECT_LT(tangent_error(m, plane, strain, {}), 1e-7);
  }
}

TEST(FeMaterialPoint, PlaneStressUniaxialPathReproducesTheResponseFunction) {
  // Uniaxial stress σ_xx, free lateral strain: ε_yy from the stress-free condition by Newton on
  // the point's own tangent; σ_xx must follow Φ (slope E, then E_t) to round-off.
  const auto mat = nicr();
  const auto m = fe::point_material(mat, true);
  fe::PointState committed;
  double eyy = 0;
  for (int k = 1; k <= 40; ++k) {
    const double exx = 0.0005 * k;
    fe::PointResponse r;
    for (int it = 0; it < 30; ++it) {
      r = fe::update_point(m, PlaneModel::PlaneStress, {exx, eyy, 0, 0}, committed);
      if (std::abs(r.stress[1]) < 1e-6) break;
      eyy -= r.stress[1] / r.tangent[1][1];
    }
    committed = r.state;
    const double phi = mixture::response_stress_Pa(mat, exx);
    EXPECT_NEAR(r.stress[0], phi, 1e-9 * phi) << "at strain " << exx;
  }
}

TEST(FeMaterialPoint, IntensityIncludesSigmaZZ) {
  // Equal triaxial stress has no deviator: σ_int = 0 only if σ_zz is counted.
  EXPECT_NEAR(fe::stress_intensity({100e6, 100e6, 100e6, 0}), 0.0, 1e-6);
  EXPECT_NEAR(fe::stress_intensity({100e6, 100e6, 0, 0}), 100e6, 1e-3);
  EXPECT_NEAR(fe::stress_intensity({0, 0, 0, fe::kSqrt2 * 50e6}), std::sqrt(3.0) * 50e6, 1e-3);
}
