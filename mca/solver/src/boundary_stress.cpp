#include "cermet/mca/boundary_stress.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace cermet::mca {

namespace {

constexpr int kPatchLinks = 2;  // the two rows behind the first (docs/theory/boundary-stress.md §3)
constexpr int kUnknowns = 9;    // σ0 and h·∂σ/∂x, h·∂σ/∂y, three components each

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

/// Cholesky solve of the symmetric positive definite normal equations; false when a pivot falls
/// below rel_tol times the largest diagonal entry (a field the patch does not determine).
bool cholesky_solve(std::array<double, kUnknowns * kUnknowns>& m, std::array<double, kUnknowns>& b,
                    double rel_tol) {
  constexpr int N = kUnknowns;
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
  // The patch: automata reached through linked faces within kPatchLinks links (at most 19).
  std::array<std::uint32_t, 64> patch;
  std::size_t size = 0, begin = 0;
  patch[size++] = std::uint32_t(i);
  for (int l = 0; l < kPatchLinks; ++l) {
    const std::size_t end = size;
    for (std::size_t k = begin; k < end; ++k)
      for_faces(a, p, patch[k], [&](const Face& f) {
        if (f.linked && size < patch.size() &&
            std::find(patch.begin(), patch.begin() + size, f.other) == patch.begin() + size)
          patch[size++] = f.other;
      });
    begin = end;
  }
  const double xi = a.ref_x[i] + a.ux[i], yi = a.ref_y[i] + a.uy[i];
  double h = 0;  // length unit of the gradient terms: the largest lever (≈ d/2)
  for_faces(a, p, i, [&](const Face& f) { h = std::max(h, f.q); });
  if (!(h > 0)) return false;
  // Least squares over the interior automata k of the patch: their sym(M_k) (7.1) against the
  // model's, M_k(p) = Σ_f (S/Ω)·q_f·sym(n_f ⊗ σ(x_f)·n_f) with x_f = x_k + q_f·n_f the contact
  // point; p = (σ0, h·∂σ/∂x, h·∂σ/∂y) in the basis E_xx, E_yy, E_xy = [[0, 1], [1, 0]].
  std::array<double, kUnknowns * kUnknowns> normal{};
  std::array<double, kUnknowns> rhs{};
  for (std::size_t n = 0; n < size; ++n) {
    const std::uint32_t k = patch[n];
    if (is_surface_automaton(a, p, k)) continue;
    const double xk = a.ref_x[k] + a.ux[k] - xi, yk = a.ref_y[k] + a.uy[k] - yi;
    std::array<double, 3 * kUnknowns> R{};
    double mk[3] = {0, 0, 0};
    for_faces(a, p, k, [&](const Face& f) {
      const double w = face_over_area * f.q, nx = f.nx, ny = f.ny;
      mk[0] += w * nx * f.tx;
      mk[1] += w * ny * f.ty;
      mk[2] += w * 0.5 * (nx * f.ty + ny * f.tx);
      // sym(n ⊗ E_b·n) as (xx, yy, xy) for b = xx, yy, xy.
      const double basis[3][3] = {
          {nx * nx, 0, 0.5 * nx * ny}, {0, ny * ny, 0.5 * nx * ny}, {nx * ny, nx * ny, 0.5}};
      const double mono[3] = {1.0, (xk + f.q * nx) / h, (yk + f.q * ny) / h};
      for (int c = 0; c < 3; ++c)
        for (int b = 0; b < 3; ++b)
          for (int r = 0; r < 3; ++r) R[r * kUnknowns + c * 3 + b] += w * mono[c] * basis[b][r];
    });
    for (int r = 0; r < 3; ++r)
      for (int u = 0; u < kUnknowns; ++u) {
        rhs[u] += R[r * kUnknowns + u] * mk[r];
        for (int v = 0; v < kUnknowns; ++v)
          normal[u * kUnknowns + v] += R[r * kUnknowns + u] * R[r * kUnknowns + v];
      }
  }
  // 1e-8: the normal matrix of three interior automata one link apart has pivots of order 1; a
  // collinear set has a zero pivot up to round-off (1e-16).
  if (!cholesky_solve(normal, rhs, 1e-8)) return false;
  out = {rhs[0], rhs[1], rhs[2]};
  return true;
}

}  // namespace cermet::mca
