#pragma once
// A traction-free circular hole of radius a in an elastic plate, loaded by the exact displacement
// of the infinite-plate solution prescribed on every automaton beyond radius b (Kirsch for remote
// principal stresses S1 along x and S2 along y; S1 = S2 is Lamé's thick cylinder). By uniqueness
// the exact field inside b is then the infinite-plate field itself: no finite-size error, and the
// automata of the first row around the hole can be compared with a closed form
// (docs/theory/boundary-stress.md §1).
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "mca_test_support.hpp"

namespace cermet::mca::test_support {

/// The infinite-plate field around a traction-free hole (Kirsch; Barber, Elasticity, §8.4.1), with
/// P = (S1 + S2)/2, Q = (S1 − S2)/2 and κ = (3 − ν)/(1 + ν) (plane stress) or 3 − 4ν (strain).
struct KirschField {
  double a_m, S1_Pa, S2_Pa, G_Pa, kappa;

  struct Polar {
    double rr, tt, rt;
  };
  Polar stress(double r, double th) const {
    const double P = 0.5 * (S1_Pa + S2_Pa), Q = 0.5 * (S1_Pa - S2_Pa);
    const double s2 = a_m * a_m / (r * r), s4 = s2 * s2;
    const double c = std::cos(2 * th), s = std::sin(2 * th);
    return {P * (1 - s2) + Q * (1 - 4 * s2 + 3 * s4) * c, P * (1 + s2) - Q * (1 + 3 * s4) * c,
            -Q * (1 + 2 * s2 - 3 * s4) * s};
  }
  /// Cartesian displacement at (x, y) from the hole's centre.
  std::array<double, 2> displacement(double x, double y) const {
    const double r = std::hypot(x, y), th = std::atan2(y, x);
    const double P = 0.5 * (S1_Pa + S2_Pa), Q = 0.5 * (S1_Pa - S2_Pa);
    const double a2 = a_m * a_m, a4 = a2 * a2;
    const double c = std::cos(2 * th), s = std::sin(2 * th);
    const double ur = P / (2 * G_Pa) * (r * (kappa - 1) / 2 + a2 / r) +
                      Q / (2 * G_Pa) * (r + (1 + kappa) * a2 / r - a4 / (r * r * r)) * c;
    const double ut = Q / (2 * G_Pa) * ((1 - kappa) * a2 / r - r - a4 / (r * r * r)) * s;
    return {ur * std::cos(th) - ut * std::sin(th), ur * std::sin(th) + ut * std::cos(th)};
  }
};

/// Polar components of an in-plane Cartesian tensor at angle th.
inline KirschField::Polar to_polar(double xx, double yy, double xy, double th) {
  const double c = std::cos(th), s = std::sin(th);
  return {xx * c * c + yy * s * s + 2 * xy * s * c, xx * s * s + yy * c * c - 2 * xy * s * c,
          (yy - xx) * s * c + xy * (c * c - s * s)};
}

struct HoleErrors {
  // Over the first row (automata with a missing face at the hole), relative to `scale`
  // (the largest |σ_θθ| on the hole).
  double hoop_max = 0, hoop_rms = 0;      ///< σ_θθ − exact at the centre
  double radial_max = 0, radial_rms = 0;  ///< σ_rr and σ_rθ − exact (the traction residual)
  double interior_max = 0;                ///< any component, automata ≥ 4 rows in, relative
  int first_row = 0, interior = 0;
  std::vector<double> row_hoop_max;  ///< rows 1, 2, 3: largest hoop error
  double scale_Pa = 0, a_eff_m = 0;
  /// Per first-row automaton: signed hoop error, linked faces, r/a, θ.
  std::vector<double> signed_hoop, r_over_a, theta;
  std::vector<int> links;
};

/// Builds the plate, loads it with the exact field, relaxes it with damping to rest and measures.
struct HoleProblem {
  double a_m = 3e-6;
  int per_radius = 10;  ///< automata per hole radius: d = a / per_radius
  double b_over_a = 3;  ///< prescribed beyond r = b
  double S1_Pa = 10e6, S2_Pa = 10e6;
  double E_Pa = 210e9, nu = 0.3;
  scene::PlaneModel plane = scene::PlaneModel::PlaneStress;
  double relax_transits = 4;  ///< relaxation time in units of b / c_shear (converged: 4 and 36
                              ///< agree to 3e-4 of the scale at 10 and 20 per radius)
  BoundaryStress boundary_stress = BoundaryStress::FaceCorrected;
  /// The hole's centre off the plate's centre, in spacings: another staircase of the same hole
  /// (the first row depends on where the circle cuts the lattice; centred, the staircase has the
  /// lattice's six-fold symmetry).
  double centre_offset_x_d = 0, centre_offset_y_d = 0;

  /// The relaxed plate, ready to measure.
  struct Relaxed {
    std::unique_ptr<Model> model;
    std::vector<double> r, th;
    std::vector<int> row;  ///< 1: has a missing face at the hole; k + 1: neighbours of row k
    KirschField field;
    double a_m, b_m, d_m;
  };
  Relaxed relax() const;
  HoleErrors run() const {
    const Relaxed x = relax();
    const auto& at = x.model->automata;
    return measure(x, at.sxx, at.syy, at.sxy);
  }
  static HoleErrors measure(const Relaxed& x, const std::vector<double>& sxx,
                            const std::vector<double>& syy, const std::vector<double>& sxy);
};

inline HoleProblem::Relaxed HoleProblem::relax() const {
  const double d = a_m / per_radius, b = b_over_a * a_m, outer = b + 2.5 * d;
  scene::Specimen s;
  s.width_m = s.height_m = 2 * outer + 2 * d;
  s.plane = plane;
  const double cx = 0.5 * s.width_m + centre_offset_x_d * d,
               cy = 0.5 * s.height_m + centre_offset_y_d * d;
  mixture::PhaseMap map = homogeneous_map(s, d / 8, mixture::Phase::Binder, 0.0);
  for (int iy = 0; iy < map.ny; ++iy)
    for (int ix = 0; ix < map.nx; ++ix) {
      const double r = std::hypot(map.x_centre(ix) - cx, map.y_centre(iy) - cy);
      if (r < a_m || r > outer) map.phase[map.index(ix, iy)] = std::uint8_t(mixture::Phase::Void);
    }
  ModelOptions mo;
  mo.automaton_size_m = d;
  auto owned = std::make_unique<Model>(build_model(map, law_of(elastic_material(E_Pa, nu)), s, mo));
  Model& m = *owned;
  auto& at = m.automata;
  const std::size_t n = at.size();
  // Effective hole radius: the hole is the union of the hexagons of the missing lattice sites.
  int missing = 0;
  for (int row = 0; row < m.lattice.rows; ++row)
    for (int col = 0; col < m.lattice.columns_in_row(row); ++col)
      missing += std::hypot(m.lattice.x_m(row, col) - cx, m.lattice.y_m(row) - cy) < a_m;
  const double a_eff = std::sqrt(missing * m.geometry().area_m2() / M_PI);
  const double G = E_Pa / (2 * (1 + nu));
  const double kappa = plane == scene::PlaneModel::PlaneStress ? (3 - nu) / (1 + nu) : 3 - 4 * nu;
  const KirschField field{a_eff, S1_Pa, S2_Pa, G, kappa};
  std::vector<double> r(n), th(n);
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = std::hypot(at.ref_x[i] - cx, at.ref_y[i] - cy);
    th[i] = std::atan2(at.ref_y[i] - cy, at.ref_x[i] - cx);
    if (r[i] >= b) at.motion[i] = kPrescribedX | kPrescribedY | kFixedSpin;
  }
  SolverSettings st;
  st.effects.plasticity = st.effects.fracture = st.effects.contact = false;
  st.effects.damping = true;
  st.boundary_stress = boundary_stress;
  const double c_shear = std::sqrt(G / 8000.0);
  st.damping_per_s = 2.0 * c_shear / b;  // about critical for the slowest modes of the annulus
  Solver solver(m, st);
  const double dt = solver.time_step_s();
  // One step moves every automaton to the exact field (spinning with the material), then the
  // lattice relaxes to its own equilibrium under the fixed outer ring.
  const double h = 1e-4 * a_m;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = at.ref_x[i] - cx, y = at.ref_y[i] - cy;
    const auto u = field.displacement(x, y);
    const auto ux = field.displacement(x + h, y), uxm = field.displacement(x - h, y);
    const auto uy = field.displacement(x, y + h), uym = field.displacement(x, y - h);
    const double spin = 0.5 * ((ux[1] - uxm[1]) - (uy[0] - uym[0])) / (2 * h);
    at.vx[i] = u[0] / dt;
    at.vy[i] = u[1] / dt;
    at.omega[i] = spin / dt;
    at.prescribed_vx[i] = at.vx[i];
    at.prescribed_vy[i] = at.vy[i];
  }
  solver.step();
  for (std::size_t i = 0; i < n; ++i) {
    at.vx[i] = at.vy[i] = at.omega[i] = 0;
    at.prescribed_vx[i] = at.prescribed_vy[i] = 0;
  }
  solver.run_steps(long(relax_transits * b / c_shear / dt));

  // Rows from the hole: row 1 has a missing face and lies at the hole; row k + 1 are the
  // neighbours of row k not yet counted.
  std::vector<int> row(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (r[i] < a_m + 2 * d && linked_count(m, i) < 6) row[i] = 1;
  for (int k = 1; k < 6; ++k)
    for (std::size_t i = 0; i < n; ++i) {
      if (row[i] != k) continue;
      for (std::uint32_t sl = at.slot_begin[i]; sl < at.slot_begin[i + 1]; ++sl) {
        const std::uint32_t p = at.slots[sl] & kSlotIndexMask;
        const std::size_t o = m.pairs.i[p] == i ? m.pairs.j[p] : m.pairs.i[p];
        if (row[o] == 0) row[o] = k + 1;
      }
    }
  return Relaxed{std::move(owned), std::move(r), std::move(th), std::move(row), field, a_m, b, d};
}

inline HoleErrors HoleProblem::measure(const Relaxed& x, const std::vector<double>& sxx,
                                       const std::vector<double>& syy,
                                       const std::vector<double>& sxy) {
  const Model& m = *x.model;
  const auto& r = x.r;
  const auto& th = x.th;
  const auto& row = x.row;
  const auto& field = x.field;
  const double a_m = x.a_m, b = x.b_m, d = x.d_m;
  const double a_eff = field.a_m;
  const std::size_t n = r.size();
  HoleErrors e;
  e.a_eff_m = a_eff;
  e.scale_Pa = 0;
  for (int k = 0; k < 360; ++k)
    e.scale_Pa = std::max(e.scale_Pa, std::abs(field.stress(a_eff, k * M_PI / 180).tt));
  e.row_hoop_max.assign(3, 0.0);
  double hoop2 = 0, rad2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto ex = field.stress(r[i], th[i]);
    const auto got = to_polar(sxx[i], syy[i], sxy[i], th[i]);
    const double dh = std::abs(got.tt - ex.tt) / e.scale_Pa;
    const double dr = std::max(std::abs(got.rr - ex.rr), std::abs(got.rt - ex.rt)) / e.scale_Pa;
    if (row[i] >= 1 && row[i] <= 3)
      e.row_hoop_max[row[i] - 1] = std::max(e.row_hoop_max[row[i] - 1], dh);
    if (row[i] == 1) {
      e.signed_hoop.push_back((got.tt - ex.tt) / e.scale_Pa);
      e.links.push_back(linked_count(m, i));
      e.r_over_a.push_back(r[i] / a_m);
      e.theta.push_back(th[i]);
      ++e.first_row;
      e.hoop_max = std::max(e.hoop_max, dh);
      e.radial_max = std::max(e.radial_max, dr);
      hoop2 += dh * dh;
      rad2 += dr * dr;
    } else if ((row[i] == 0 || row[i] >= 4) && r[i] < b - 2 * d) {
      ++e.interior;
      e.interior_max = std::max({e.interior_max, dh, dr});
    }
  }
  e.hoop_rms = std::sqrt(hoop2 / std::max(1, e.first_row));
  e.radial_rms = std::sqrt(rad2 / std::max(1, e.first_row));
  return e;
}

}  // namespace cermet::mca::test_support
