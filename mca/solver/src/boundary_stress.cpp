#include "cermet/mca/boundary_stress.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace cermet::mca {

namespace {

constexpr int kPatchLinks = 2;  // the two rows behind the first (docs/theory/boundary-stress.md §3)
constexpr int kFields = 7;      // constant (3) and equilibrated linear (4) stress fields

struct Face {
  double q, nx, ny, tx, ty;  // lever, outward normal, traction on this automaton's face
  std::uint32_t other;
  bool linked;
};

template <class Fn>
void for_faces(const AutomatonArrays& a, const PairArrays& p, std::size_t k, Fn&& fn) {
  for (std::uint32_t s = a.slot_begin[k]; s < a.slot_begin[k + 1]; ++s) {
    const std::uint32_t e = a.slots[s];
    const std::uint32_t pr = e & kSlotIndexMask;
    const bool is_j = (e & kSlotIsJ) != 0;
    const double sg = p.sigma[pr], tu = p.tau[pr];
    Face f;
    f.linked = p.state[pr] == std::uint8_t(PairState::Linked);
    f.q = is_j ? p.q_j[pr] : p.q_i[pr];
    f.nx = is_j ? -p.nx[pr] : p.nx[pr];
    f.ny = is_j ? -p.ny[pr] : p.ny[pr];
    // σ·n + τ·t with t = e_z × n: the same formula on both sides (n and t both flip).
    f.tx = sg * f.nx - tu * f.ny;
    f.ty = sg * f.ny + tu * f.nx;
    f.other = is_j ? p.i[pr] : p.j[pr];
    fn(f);
  }
}

/// The stress fields of the fit at (x, y) (in units of h), out[j] = (xx, yy, xy): the three
/// constant ones and the linear ones of the Airy functions x³, x²y, xy², y³ (σ_xx = φ_,yy,
/// σ_yy = φ_,xx, σ_xy = −φ_,xy), which are every linear field in equilibrium without body forces.
void fields(double x, double y, double (&out)[kFields][3]) {
  const double f[kFields][3] = {{1, 0, 0},          {0, 1, 0},          {0, 0, 1},    {0, 6 * x, 0},
                                {0, 2 * y, -2 * x}, {2 * x, 0, -2 * y}, {6 * y, 0, 0}};
  for (int j = 0; j < kFields; ++j)
    for (int c = 0; c < 3; ++c) out[j][c] = f[j][c];
}

/// Cholesky solve of the normal equations; false when a pivot falls below rel_tol times the
/// largest diagonal entry (a field the patch does not determine).
bool cholesky_solve(std::array<double, kFields * kFields>& m, std::array<double, kFields>& b,
                    double rel_tol) {
  constexpr int N = kFields;
  double dmax = 0;
  for (int i = 0; i < N; ++i) dmax = std::max(dmax, m[i * N + i]);
  if (!(dmax > 0)) return false;
  for (int c = 0; c < N; ++c) {
    double d = m[c * N + c];
    for (int k = 0; k < c; ++k) d -= m[c * N + k] * m[c * N + k];
    if (!(d > rel_tol * dmax)) return false;
    d = std::sqrt(d);
    m[c * N + c] = d;
    for (int r = c + 1; r < N; ++r) {
      double s = m[r * N + c];
      for (int k = 0; k < c; ++k) s -= m[r * N + k] * m[c * N + k];
      m[r * N + c] = s / d;
    }
  }
  for (int r = 0; r < N; ++r) {
    double s = b[r];
    for (int k = 0; k < r; ++k) s -= m[r * N + k] * b[k];
    b[r] = s / m[r * N + r];
  }
  for (int r = N - 1; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < N; ++k) s -= m[k * N + r] * b[k];
    b[r] = s / m[r * N + r];
  }
  return true;
}

}  // namespace

bool is_surface_automaton(const AutomatonArrays& a, const PairArrays& p, std::size_t i) {
  int n = 0;
  for_faces(a, p, i, [&](const Face& f) { n += f.linked; });
  return n < 6;
}

bool patch_fit_stress(const AutomatonArrays& a, const PairArrays& p, std::size_t i,
                      double face_over_area, InPlaneStress& out) {
  // The patch: automata of i's material reached through linked faces within kPatchLinks links
  // (at most 19 on the lattice; the bound only guards a malformed adjacency). One material only:
  // across a phase boundary the stress jumps (a stiff particle carries more at the same strain)
  // and a smooth fit would hand the binder some of the particle's stress.
  const std::uint16_t material = a.material[i];
  std::array<std::uint32_t, 32> patch;
  std::size_t size = 0, begin = 0;
  patch[size++] = std::uint32_t(i);
  for (int l = 0; l < kPatchLinks; ++l) {
    const std::size_t end = size;
    for (std::size_t k = begin; k < end; ++k)
      for_faces(a, p, patch[k], [&](const Face& f) {
        if (f.linked && a.material[f.other] == material && size < patch.size() &&
            std::find(patch.begin(), patch.begin() + size, f.other) == patch.begin() + size)
          patch[size++] = f.other;
      });
    begin = end;
  }
  const double xi = a.ref_x[i] + a.ux[i], yi = a.ref_y[i] + a.uy[i];
  double h = 0;  // length unit of the linear fields: the largest lever (≈ d/2)
  for_faces(a, p, i, [&](const Face& f) { h = std::max(h, f.q); });
  if (!(h > 0)) return false;
  // Least squares over the interior automata k of the patch: their sym(M_k) of (7.1) against the
  // model's, sym M_k(c) = Σ_f (S/Ω)·q_f·sym(n_f ⊗ σ(x_f)·n_f), σ = Σ_j c_j·B_j, x_f = x_k + q_f·n_f
  // the contact point (boundary-stress.md (3.2)).
  std::array<double, kFields * kFields> normal{};
  std::array<double, kFields> rhs{};
  double B[kFields][3];
  for (std::size_t n = 0; n < size; ++n) {
    const std::uint32_t k = patch[n];
    if (is_surface_automaton(a, p, k)) continue;
    const double xk = a.ref_x[k] + a.ux[k] - xi, yk = a.ref_y[k] + a.uy[k] - yi;
    double R[3][kFields] = {};
    double mk[3] = {0, 0, 0};
    for_faces(a, p, k, [&](const Face& f) {
      const double w = face_over_area * f.q, nx = f.nx, ny = f.ny;
      mk[0] += w * nx * f.tx;
      mk[1] += w * ny * f.ty;
      mk[2] += w * 0.5 * (nx * f.ty + ny * f.tx);
      fields((xk + f.q * nx) / h, (yk + f.q * ny) / h, B);
      for (int j = 0; j < kFields; ++j) {
        const double tx = B[j][0] * nx + B[j][2] * ny, ty = B[j][2] * nx + B[j][1] * ny;
        R[0][j] += w * nx * tx;
        R[1][j] += w * ny * ty;
        R[2][j] += w * 0.5 * (nx * ty + ny * tx);
      }
    });
    for (int r = 0; r < 3; ++r)
      for (int u = 0; u < kFields; ++u) {
        rhs[u] += R[r][u] * mk[r];
        for (int v = 0; v < kFields; ++v) normal[u * kFields + v] += R[r][u] * R[r][v];
      }
  }
  // 1e-10: interior automata spread over two rows give pivots of order 1e-2 of the largest; one
  // row of them (collinear centres) leaves a pivot at round-off, 1e-16.
  if (!cholesky_solve(normal, rhs, 1e-10)) return false;
  // At x_i the linear fields vanish: σ = (c_0, c_1, c_2).
  out = {rhs[0], rhs[1], rhs[2]};
  return true;
}

}  // namespace cermet::mca
