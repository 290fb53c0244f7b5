#include "cermet/fe/material_point.hpp"

#include <cmath>

#include "cermet/mixture/j2_return.hpp"

namespace cermet::fe {

namespace {

mixture::PlaneStress3 to_plane_stress3(const Mandel4& s) {
  return {s[0], s[1], s[3] / kSqrt2, s[2]};
}
Mandel4 to_mandel(const mixture::PlaneStress3& s) { return {s.xx, s.yy, s.zz, kSqrt2 * s.xy}; }

/// 3×3 inverse of the in-plane Mandel block (xx, yy, √2xy).
std::array<std::array<double, 3>, 3> inverse3(const std::array<std::array<double, 3>, 3>& a) {
  const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                     a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  std::array<std::array<double, 3>, 3> r{};
  r[0][0] = (a[1][1] * a[2][2] - a[1][2] * a[2][1]) / det;
  r[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
  r[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
  r[1][0] = (a[1][2] * a[2][0] - a[1][0] * a[2][2]) / det;
  r[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
  r[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
  r[2][0] = (a[1][0] * a[2][1] - a[1][1] * a[2][0]) / det;
  r[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
  r[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
  return r;
}

constexpr int kInPlane[3] = {0, 1, 3};  // Mandel slots of xx, yy, √2xy

PointResponse update_3d(const PointMaterial& m, const Mandel4& strain,
                        const PointState& committed) {
  PointResponse out;
  const double G = m.shear_modulus_Pa, lambda = m.lame_lambda_Pa, E = m.youngs_modulus_Pa,
               nu = m.poisson_ratio;
  Mandel4 elastic_strain;
  for (int i = 0; i < 4; ++i) elastic_strain[i] = strain[i] - committed.plastic_strain[i];
  const double tr = elastic_strain[0] + elastic_strain[1] + elastic_strain[2];
  Mandel4 trial;
  for (int i = 0; i < 4; ++i) trial[i] = 2.0 * G * elastic_strain[i] + (i < 3 ? lambda * tr : 0.0);
  out.tangent = elastic_tangent(m, scene::PlaneModel::PlaneStrain);
  out.stress = trial;
  out.state = committed;
  if (!m.plastic) return out;

  const auto trial3 = to_plane_stress3(trial);
  const auto r =
      mixture::radial_return_3d(trial3, committed.eq_plastic_strain, mixture::j2_parameters_of(m));
  if (!r.yielded) return out;
  out.yielded = true;
  out.stress = to_mandel(mixture::apply_return(trial3, r, false));
  // Plastic strain from the elastic law, so that trial and returned states stay exactly consistent.
  const double trs = out.stress[0] + out.stress[1] + out.stress[2];
  for (int i = 0; i < 4; ++i)
    out.state.plastic_strain[i] =
        strain[i] - ((1.0 + nu) * out.stress[i] - (i < 3 ? nu * trs : 0.0)) / E;
  out.state.eq_plastic_strain = committed.eq_plastic_strain + r.plastic_strain_increment;

  // Consistent tangent (Simo & Hughes Box 3.2), n the unit trial deviator.
  const double mean = trial3.xx + trial3.yy + trial3.zz;
  Mandel4 n = {trial[0] - mean / 3.0, trial[1] - mean / 3.0, trial[2] - mean / 3.0, trial[3]};
  const double norm = std::sqrt(dot(n, n));
  for (auto& v : n) v /= norm;
  const double theta = r.deviator_scale;
  const double theta_bar = 1.0 / (1.0 + m.hardening_modulus_Pa / (3.0 * G)) - (1.0 - theta);
  const double K = m.bulk_modulus_Pa;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double one_one = (i < 3 && j < 3) ? 1.0 : 0.0;
      out.tangent[i][j] = K * one_one + 2.0 * G * theta * ((i == j ? 1.0 : 0.0) - one_one / 3.0) -
                          2.0 * G * theta_bar * n[i] * n[j];
    }
  return out;
}

PointResponse update_plane_stress(const PointMaterial& m, const Mandel4& strain,
                                  const PointState& committed) {
  PointResponse out;
  const double E = m.youngs_modulus_Pa, nu = m.poisson_ratio, G = m.shear_modulus_Pa;
  const double exx = strain[0] - committed.plastic_strain[0];
  const double eyy = strain[1] - committed.plastic_strain[1];
  const double exy = strain[3] - committed.plastic_strain[3];
  const double f = E / (1.0 - nu * nu);
  const Mandel4 trial = {f * (exx + nu * eyy), f * (eyy + nu * exx), 0.0, 2.0 * G * exy};
  out.tangent = elastic_tangent(m, scene::PlaneModel::PlaneStress);
  out.stress = trial;
  out.state = committed;
  if (!m.plastic) return out;

  const auto trial3 = to_plane_stress3(trial);
  const auto r = mixture::plane_stress_return(trial3, committed.eq_plastic_strain,
                                              mixture::j2_parameters_of(m));
  if (!r.yielded) return out;
  out.yielded = true;
  out.stress = to_mandel(mixture::apply_return(trial3, r, true));
  const Mandel4& s = out.stress;
  auto& ep = out.state.plastic_strain;
  ep[0] = strain[0] - (s[0] - nu * s[1]) / E;
  ep[1] = strain[1] - (s[1] - nu * s[0]) / E;
  ep[3] = strain[3] - s[3] / (2.0 * G);
  ep[2] = -(ep[0] + ep[1]);  // isochoric flow: the out-of-plane plastic strain
  out.state.eq_plastic_strain = committed.eq_plastic_strain + r.plastic_strain_increment;

  // Consistent tangent of the projected plane-stress return (Simo & Hughes §3.4).
  const double dl = r.plastic_multiplier, H = m.hardening_modulus_Pa;
  const std::array<std::array<double, 3>, 3> P = {
      {{2.0 / 3.0, -1.0 / 3.0, 0.0}, {-1.0 / 3.0, 2.0 / 3.0, 0.0}, {0.0, 0.0, 1.0}}};
  std::array<std::array<double, 3>, 3> A = {
      {{1.0 / E, -nu / E, 0.0}, {-nu / E, 1.0 / E, 0.0}, {0.0, 0.0, 1.0 / (2.0 * G)}}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) A[i][j] += dl * P[i][j];
  const auto Xi = inverse3(A);
  const double sv[3] = {s[0], s[1], s[3]};
  double Ps[3], XiPs[3];
  for (int i = 0; i < 3; ++i) Ps[i] = P[i][0] * sv[0] + P[i][1] * sv[1] + P[i][2] * sv[2];
  for (int i = 0; i < 3; ++i) XiPs[i] = Xi[i][0] * Ps[0] + Xi[i][1] * Ps[1] + Xi[i][2] * Ps[2];
  const double xi = sv[0] * Ps[0] + sv[1] * Ps[1] + sv[2] * Ps[2];
  const double beta = (2.0 / 3.0) * H * xi / (1.0 - (2.0 / 3.0) * H * dl);
  const double denominator = Ps[0] * XiPs[0] + Ps[1] * XiPs[1] + Ps[2] * XiPs[2] + beta;
  out.tangent = Matrix4{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      out.tangent[kInPlane[i]][kInPlane[j]] = Xi[i][j] - XiPs[i] * XiPs[j] / denominator;
  return out;
}

}  // namespace

PointMaterial point_material(const mixture::Material& mat, bool plasticity) {
  PointMaterial m;
  m.youngs_modulus_Pa = mat.youngs_modulus_Pa;
  m.poisson_ratio = mat.poisson_ratio;
  m.shear_modulus_Pa = mat.shear_modulus_Pa();
  m.bulk_modulus_Pa = mat.bulk_modulus_Pa();
  m.lame_lambda_Pa = mat.lame_lambda_Pa();
  m.plastic = plasticity && !mat.elastic_brittle();
  m.initial_yield_Pa = m.plastic ? mat.yield_stress_Pa : mixture::kNone;
  m.hardening_modulus_Pa = m.plastic ? mat.hardening_modulus_Pa() : 0.0;
  return m;
}

Matrix4 elastic_tangent(const PointMaterial& m, scene::PlaneModel plane) {
  Matrix4 C{};
  const double G = m.shear_modulus_Pa;
  if (plane == scene::PlaneModel::PlaneStrain) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) C[i][j] = m.lame_lambda_Pa + (i == j ? 2.0 * G : 0.0);
    C[3][3] = 2.0 * G;
  } else {
    const double f = m.youngs_modulus_Pa / (1.0 - m.poisson_ratio * m.poisson_ratio);
    C[0][0] = C[1][1] = f;
    C[0][1] = C[1][0] = f * m.poisson_ratio;
    C[3][3] = 2.0 * G;
  }
  return C;
}

PointResponse update_point(const PointMaterial& m, scene::PlaneModel plane, const Mandel4& strain,
                           const PointState& committed) {
  return plane == scene::PlaneModel::PlaneStrain ? update_3d(m, strain, committed)
                                                 : update_plane_stress(m, strain, committed);
}

double stress_intensity(const Mandel4& s) {
  const double m = mean_stress(s);
  const double dx = s[0] - m, dy = s[1] - m, dz = s[2] - m;
  return std::sqrt(1.5 * (dx * dx + dy * dy + dz * dz + s[3] * s[3]));
}

}  // namespace cermet::fe
