#include "cermet/mca/boundary_stress.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace cermet::mca {

namespace {

constexpr int kPatchLinks = 2;  // the two rows behind the first (docs/theory/boundary-stress.md §3)
constexpr int kFields = 7;      // constant (3) and equilibrated linear (4) stress fields

struct Face {
  double q;  // lever
  std::uint32_t other;
  bool linked;
};

template <class Fn>
void for_faces(const AutomatonArrays& a, const PairArrays& p, std::size_t k, Fn&& fn) {
  for (std::uint32_t s = a.slot_begin[k]; s < a.slot_begin[k + 1]; ++s) {
    const std::uint32_t e = a.slots[s];
    const std::uint32_t pr = e & kSlotIndexMask;
    const bool is_j = (e & kSlotIsJ) != 0;
    fn(Face{is_j ? p.q_j[pr] : p.q_i[pr], is_j ? p.i[pr] : p.j[pr],
            p.state[pr] == std::uint8_t(PairState::Linked)});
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

/// Cholesky factor of the normal matrix in place (lower triangle); false when a pivot falls
/// below rel_tol times the largest diagonal entry (a field the patch does not determine).
bool cholesky(std::array<double, kFields * kFields>& m, double rel_tol) {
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
  return true;
}

/// Solves L·Lᵀ·x = b with the factor of cholesky().
void cholesky_solve(const std::array<double, kFields * kFields>& m,
                    std::array<double, kFields>& b) {
  constexpr int N = kFields;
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
}

}  // namespace

bool is_surface_automaton(const AutomatonArrays& a, const PairArrays& p, std::size_t i) {
  int n = 0;
  for_faces(a, p, i, [&](const Face& f) { n += f.linked; });
  return n < 6;
}

bool patch_fit_weights(const AutomatonArrays& a, const PairArrays& p, std::size_t i,
                       const std::uint8_t* surface, std::vector<FitWeight>& out) {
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
  // Least squares over the interior automata k of the patch: their tensors σ^k against the
  // model's σ(x_k) = Σ_j c_j·B_j(ξ_k), ξ_k = (x_k − x_i)/h (boundary-stress.md (4.2)). An
  // interior automaton's tensor of a linear field is the field at its centre: its six faces are
  // symmetric about it. Normal equations N·c = Σ_k B(ξ_k)ᵀ·σ^k.
  std::array<double, kFields * kFields> normal{};
  std::array<std::uint32_t, 32> used;
  std::array<std::array<double, 2>, 32> xi_used;
  std::size_t n_used = 0;
  double B[kFields][3];
  for (std::size_t n = 0; n < size; ++n) {
    const std::uint32_t k = patch[n];
    if (surface[k]) continue;
    const double x = (a.ref_x[k] + a.ux[k] - xi) / h, y = (a.ref_y[k] + a.uy[k] - yi) / h;
    fields(x, y, B);
    for (int u = 0; u < kFields; ++u)
      for (int v = 0; v < kFields; ++v)
        for (int r = 0; r < 3; ++r) normal[u * kFields + v] += B[u][r] * B[v][r];
    used[n_used] = k;
    xi_used[n_used++] = {x, y};
  }
  // 1e-8: interior automata spread over two rows give pivots of order 1e-2 of the largest; one
  // row of them (collinear centres) leaves a pivot at round-off, 1e-16.
  if (n_used == 0 || !cholesky(normal, 1e-8)) return false;
  // The fit at ξ = 0 is (c_0, c_1, c_2) = rows 0–2 of N⁻¹ times the right-hand side, so
  // W_k = (N⁻¹)_{0..2, ·}·B(ξ_k)ᵀ. Rows of N⁻¹ from N·x = e_r (N is symmetric).
  std::array<std::array<double, kFields>, 3> inv_rows;
  for (int r = 0; r < 3; ++r) {
    inv_rows[r].fill(0.0);
    inv_rows[r][r] = 1.0;
    cholesky_solve(normal, inv_rows[r]);
  }
  const std::size_t first = out.size();
  double amplification = 0;
  for (std::size_t n = 0; n < n_used; ++n) {
    fields(xi_used[n][0], xi_used[n][1], B);
    FitWeight t{used[n], {}};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        double w = 0;
        for (int j = 0; j < kFields; ++j) w += inv_rows[r][j] * B[j][c];
        t.w[r][c] = w;
      }
    double row_max = 0;
    for (int r = 0; r < 3; ++r)
      row_max = std::max(row_max, std::abs(t.w[r][0]) + std::abs(t.w[r][1]) + std::abs(t.w[r][2]));
    amplification += row_max;
    out.push_back(t);
  }
  if (!(amplification <= kMaxPatchAmplification)) {
    out.resize(first);
    return false;
  }
  return true;
}

}  // namespace cermet::mca
