// Unit-stride stage kernels (lattice_kernels.hpp). The loop bodies are those of the scalar
// solver, arithmetic for arithmetic, so the numbers do not change; only the addressing does.
#include "lattice_kernels.hpp"

#include <cmath>

#include "cermet/mixture/stress_measures.hpp"

// "No loop-carried dependence" for the vectoriser: GCC's ivdep, clang's assume_safety (the
// __restrict views already say so; the pragma keeps GCC from versioning the loops).
#if defined(__clang__)
#define CERMET_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#else
#define CERMET_IVDEP _Pragma("GCC ivdep")
#endif

namespace cermet::mca::stages {

namespace {
constexpr std::uint8_t kLinked = 0;  // PairState::Linked
}

namespace {

/// The unit-stride views of one pair run on the automata both stages read.
struct RunMotion {
  const double* __restrict qi, * __restrict qj;
  const double* __restrict rxi, * __restrict rxj, * __restrict ryi, * __restrict ryj;
  const double* __restrict uxi, * __restrict uxj, * __restrict uyi, * __restrict uyj;
  const double* __restrict sxi, * __restrict sxj, * __restrict syi, * __restrict syj;
  const double* __restrict sti, * __restrict stj;
  const double* __restrict g_i, * __restrict g_j;

  RunMotion(const MotionView& v, const PairRun& r)
      : qi(v.q_i + r.first_pair),
        qj(v.q_j + r.first_pair),
        rxi(v.ref_x + r.first_i),
        rxj(v.ref_x + r.first_j),
        ryi(v.ref_y + r.first_i),
        ryj(v.ref_y + r.first_j),
        uxi(v.ux + r.first_i),
        uxj(v.ux + r.first_j),
        uyi(v.uy + r.first_i),
        uyj(v.uy + r.first_j),
        sxi(v.dx_step + r.first_i),
        sxj(v.dx_step + r.first_j),
        syi(v.dy_step + r.first_i),
        syj(v.dy_step + r.first_j),
        sti(v.dtheta_step + r.first_i),
        stj(v.dtheta_step + r.first_j),
        g_i(v.shear_Pa + r.first_i),
        g_j(v.shear_Pa + r.first_j) {}
};

struct PairMotion {
  double nx, ny;  ///< current unit normal i → j
  double dr, dl;  ///< normal and tangential relative displacement of the step (m)
  double inv_Q;   ///< 1/Q, Q = q_i·G_j + q_j·G_i
};

/// The step's relative motion of pair t of a run. Both pair stages call it on the same inputs
/// (the q change only in the pair update, after it), so they see the same bits; recomputing it
/// costs less than storing three pair arrays and reading them back (memory-bound at 4×10⁴
/// automata, docs/theory/kernel-layout.md §3).
template <bool Rotation>
inline PairMotion pair_motion(const RunMotion& m, std::uint32_t t) {
  const double ddx = m.sxj[t] - m.sxi[t], ddy = m.syj[t] - m.syi[t];
  const double Dx = (m.rxj[t] - m.rxi[t]) + (m.uxj[t] - m.uxi[t]);
  const double Dy = (m.ryj[t] - m.ryi[t]) + (m.uyj[t] - m.uyi[t]);
  const double r_new = std::sqrt(Dx * Dx + Dy * Dy);
  // r_new − r_old free of cancellation: (|D|² − |D − δ|²)/(|D| + |D − δ|), where the old length
  // of a linked pair is q_i + q_j (kept equal to it step by step). One division gives both
  // 1/r_new and 1/(r_new + r_old).
  const double r_sum = r_new + (m.qi[t] + m.qj[t]);
  const double inv_product = 1.0 / (r_new * r_sum);
  const double inv_r = r_sum * inv_product;
  PairMotion out;
  out.dr = (ddx * (2.0 * Dx - ddx) + ddy * (2.0 * Dy - ddy)) * (r_new * inv_product);
  out.nx = Dx * inv_r;
  out.ny = Dy * inv_r;
  out.dl = -ddx * out.ny + ddy * out.nx;  // relative displacement along t = (−n_y, n_x)
  if constexpr (Rotation) out.dl -= m.sti[t] * m.qi[t] + m.stj[t] * m.qj[t];
  out.inv_Q = 1.0 / (m.qi[t] * m.g_j[t] + m.qj[t] * m.g_i[t]);
  return out;
}

}  // namespace

MotionView motion_view_of(AutomatonArrays& a, PairArrays& p) {
  return {p.q_i.data(),         p.q_j.data(),     a.ref_x.data(),   a.ref_y.data(),
          a.ux.data(),          a.uy.data(),      a.dx_step.data(), a.dy_step.data(),
          a.dtheta_step.data(), a.shear_Pa.data()};
}

template <bool Rotation>
void pair_kinematics(const KinematicsView& v, const PairRun* first, const PairRun* last) {
  for (const PairRun* run = first; run != last; ++run) {
    const RunMotion m(v.motion, *run);
    const std::size_t k0 = run->first_pair;
    const std::uint32_t len = run->length;
    const std::uint8_t* __restrict state = v.state + k0;
    double* __restrict nx_out = v.nx + k0;
    double* __restrict ny_out = v.ny + k0;
    double* __restrict dei_out = v.deps_i + k0;
    double* __restrict dej_out = v.deps_j + k0;
    CERMET_IVDEP
    for (std::uint32_t t = 0; t < len; ++t) {
      const PairMotion pm = pair_motion<Rotation>(m, t);
      nx_out[t] = pm.nx;
      ny_out[t] = pm.ny;
      // Predictor: split by shear stiffness alone (equal 2G·Δε on both sides); zero when
      // unlinked (an unlinked pair adds nothing to the automata's mean stress).
      const double linked = state[t] == kLinked ? 1.0 : 0.0;
      const double w = linked * pm.dr * pm.inv_Q;
      dei_out[t] = w * m.g_j[t];
      dej_out[t] = w * m.g_i[t];
    }
  }
}
template void pair_kinematics<false>(const KinematicsView&, const PairRun*, const PairRun*);
template void pair_kinematics<true>(const KinematicsView&, const PairRun*, const PairRun*);

template <bool Rotation>
void pair_update(const PairUpdateView& v, const PairRun* first, const PairRun* last) {
  for (const PairRun* run = first; run != last; ++run) {
    const RunMotion m(v.motion, *run);
    const std::size_t k0 = run->first_pair, i0 = run->first_i, j0 = run->first_j;
    const std::uint32_t len = run->length;
    const std::uint8_t* __restrict state = v.state + k0;
    const double* __restrict D_i = v.mean_coupling + i0;
    const double* __restrict D_j = v.mean_coupling + j0;
    const double* __restrict dm_i = v.mean_increment + i0;
    const double* __restrict dm_j = v.mean_increment + j0;
    double* __restrict qi_io = v.motion.q_i + k0;
    double* __restrict qj_io = v.motion.q_j + k0;
    double* __restrict sigma = v.sigma + k0;
    double* __restrict tau = v.tau + k0;
    double* __restrict dl_out = v.unlinked_dl + k0;
    CERMET_IVDEP
    for (std::uint32_t t = 0; t < len; ++t) {
      const PairMotion pm = pair_motion<Rotation>(m, t);
      const double qi = m.qi[t], qj = m.qj[t];
      const double bi = D_i[t] * dm_i[t], bj = D_j[t] * dm_j[t];
      // q_i·Δε_i + q_j·Δε_j = Δr and 2G_i·Δε_i + b_i = 2G_j·Δε_j + b_j, solved with 1/Q.
      const double gi = m.g_i[t], gj = m.g_j[t];
      const double half_inv_Q = 0.5 * pm.inv_Q;
      const double dei = (2.0 * gj * pm.dr - qj * (bi - bj)) * half_inv_Q;
      const double dej = (2.0 * gi * pm.dr + qi * (bi - bj)) * half_inv_Q;
      // Shear: τ equal on both sides, Δτ = 2·Δl / (q_i/G_i + q_j/G_j) = 2·Δl·G_i·G_j/Q.
      const double dtau = 2.0 * pm.dl * (gi * gj) * pm.inv_Q;
      const bool linked = state[t] == kLinked;
      sigma[t] = linked ? sigma[t] + 2.0 * gi * dei + bi : sigma[t];
      tau[t] = linked ? tau[t] + dtau : tau[t];
      qi_io[t] = linked ? qi * (1.0 + dei) : qi;
      qj_io[t] = linked ? qj * (1.0 + dej) : qj;
      // The slip of an unlinked pair drives its contact friction (the bond-force pass).
      if (!linked) dl_out[t] = pm.dl;
    }
  }
}
template void pair_update<false>(const PairUpdateView&, const PairRun*, const PairRun*);
template void pair_update<true>(const PairUpdateView&, const PairRun*, const PairRun*);

template <bool Rotation>
double step_slip(const MotionView& v, std::uint32_t pair, std::uint32_t i, std::uint32_t j) {
  return pair_motion<Rotation>(RunMotion(v, PairRun{pair, i, j, 1}), 0).dl;
}
template double step_slip<false>(const MotionView&, std::uint32_t, std::uint32_t, std::uint32_t);
template double step_slip<true>(const MotionView&, std::uint32_t, std::uint32_t, std::uint32_t);

namespace {

/// Per-slot base pointers of a face run: the side's array at the slot's first pair, or the
/// zero run for a missing face (which then adds exact zeros, as a missing face does).
template <class T>
const T* slot_base(const FaceRun& r, int s, const T* on_i, const T* on_j, const T* zeros) {
  if (r.side[s] == 0) return zeros;
  return (r.side[s] == 1 ? on_i : on_j) + r.first_pair[s];
}
template <class T>
const T* slot_base(const FaceRun& r, int s, const T* both, const T* zeros) {
  return r.side[s] == 0 ? zeros : both + r.first_pair[s];
}

}  // namespace

void averaged_stress(const FaceStressView& v, const FaceRun* first, const FaceRun* last,
                     double face_over_area) {
  for (const FaceRun* run = first; run != last; ++run) {
    const FaceRun& r = *run;
    const std::uint8_t* st[6];
    const double *q[6], *nxs[6], *nys[6], *sg[6], *tu[6];
    for (int s = 0; s < 6; ++s) {
      st[s] = slot_base(r, s, v.state, v.zero_states);
      q[s] = slot_base(r, s, v.q_i, v.q_j, v.zeros);
      nxs[s] = slot_base(r, s, v.nx, v.zeros);
      nys[s] = slot_base(r, s, v.ny, v.zeros);
      sg[s] = slot_base(r, s, v.sigma, v.zeros);
      tu[s] = slot_base(r, s, v.tau, v.zeros);
    }
    double* __restrict sxx = v.sxx + r.first_automaton;
    double* __restrict syy = v.syy + r.first_automaton;
    double* __restrict sxy = v.sxy + r.first_automaton;
    const std::uint32_t len = r.length;
    CERMET_IVDEP
    for (std::uint32_t t = 0; t < len; ++t) {
      double mxx = 0, mxy = 0, myx = 0, myy = 0, axx = 0, axy = 0, ayy = 0;
#pragma GCC unroll 6
      for (int s = 0; s < 6; ++s) {
        // Faces that carry force count: linked ones, and unlinked ones in contact (an open crack
        // face carries nothing).
        const double sgs = sg[s][t], tus = tu[s][t];
        const bool carries = st[s][t] == kLinked || sgs != 0.0;
        const double qs = carries ? q[s][t] : 0.0;
        const double nx = nxs[s][t], ny = nys[s][t];
        // traction σ·n + τ·t with t = (−n_y, n_x)
        const double tx = sgs * nx - tus * ny, ty = sgs * ny + tus * nx;
        mxx += qs * nx * tx;
        mxy += qs * nx * ty;
        myx += qs * ny * tx;
        myy += qs * ny * ty;
        axx += qs * nx * nx;
        axy += qs * nx * ny;
        ayy += qs * ny * ny;
      }
      mxx *= face_over_area;
      mxy *= face_over_area;
      myx *= face_over_area;
      myy *= face_over_area;
      axx *= face_over_area;
      axy *= face_over_area;
      ayy *= face_over_area;
      const double det = axx * ayy - axy * axy;
      // T = A⁻¹·M, then the symmetric part; with too few faces for a tensor (an almost detached
      // automaton) the uncorrected average.
      const bool invert = det > 0.05;
      const double inv_det = invert ? 1.0 / det : 0.0;
      const double ixx = invert ? ayy * inv_det : 1.0, iyy = invert ? axx * inv_det : 1.0;
      const double ixy = invert ? -axy * inv_det : 0.0;
      const double txx = ixx * mxx + ixy * myx, txy = ixx * mxy + ixy * myy;
      const double tyx = ixy * mxx + iyy * myx, tyy = ixy * mxy + iyy * myy;
      sxx[t] = txx;
      syy[t] = tyy;
      sxy[t] = 0.5 * (txy + tyx);
    }
  }
}

void mean_increment(const MeanIncrementView& v, const FaceRun* first, const FaceRun* last) {
  for (const FaceRun* run = first; run != last; ++run) {
    const FaceRun& r = *run;
    const double *q[6], *de[6];
    for (int s = 0; s < 6; ++s) {
      q[s] = slot_base(r, s, v.q_i, v.q_j, v.zeros);
      de[s] = slot_base(r, s, v.deps_i, v.deps_j, v.zeros);
    }
    const double* __restrict factor = v.mean_factor + r.first_automaton;
    double* __restrict out = v.mean_increment + r.first_automaton;
    const std::uint32_t len = r.length;
    CERMET_IVDEP
    for (std::uint32_t t = 0; t < len; ++t) {
      double acc = 0;
#pragma GCC unroll 6
      for (int s = 0; s < 6; ++s) acc += q[s][t] * de[s][t];
      out[t] = factor[t] * acc;
    }
  }
}

template <bool Rotation>
void gather_forces(const GatherView& v, const FaceRun* first, const FaceRun* last) {
  for (const FaceRun* run = first; run != last; ++run) {
    const FaceRun& r = *run;
    const double *fxs[6], *fys[6], *tqs[6];
    double sign[6];
    for (int s = 0; s < 6; ++s) {
      fxs[s] = slot_base(r, s, v.fx, v.zeros);
      fys[s] = slot_base(r, s, v.fy, v.zeros);
      tqs[s] = slot_base(r, s, v.torque_i, v.torque_j, v.zeros);
      sign[s] = r.side[s] == 1 ? 1.0 : r.side[s] == 2 ? -1.0 : 0.0;
    }
    double* __restrict afx = v.force_x + r.first_automaton;
    double* __restrict afy = v.force_y + r.first_automaton;
    double* __restrict atq = v.torque + r.first_automaton;
    const std::uint32_t len = r.length;
    CERMET_IVDEP
    for (std::uint32_t t = 0; t < len; ++t) {
      double fx = 0, fy = 0, tq = 0;
#pragma GCC unroll 6
      for (int s = 0; s < 6; ++s) {
        fx += sign[s] * fxs[s][t];
        fy += sign[s] * fys[s][t];
        if constexpr (Rotation) tq += tqs[s][t];
      }
      afx[t] = fx;
      afy[t] = fy;
      atq[t] = tq;
    }
  }
}
template void gather_forces<false>(const GatherView&, const FaceRun*, const FaceRun*);
template void gather_forces<true>(const GatherView&, const FaceRun*, const FaceRun*);

template <bool Plastic, bool Fracture, bool Rotation, bool PlaneStrain>
void linked_bond_forces(const BondForceView& v, const PairRun* first, const PairRun* last) {
  const double S = v.contact_length_m;
  for (const PairRun* run = first; run != last; ++run) {
    const std::size_t k0 = run->first_pair, i0 = run->first_i, j0 = run->first_j;
    const std::uint32_t len = run->length;
    const std::uint8_t* __restrict yld_i = v.yielded + i0;
    const std::uint8_t* __restrict yld_j = v.yielded + j0;
    const double* __restrict cen_i = v.ret_centre + i0;
    const double* __restrict cen_j = v.ret_centre + j0;
    const double* __restrict ccs_i = v.ret_centre_scale + i0;
    const double* __restrict ccs_j = v.ret_centre_scale + j0;
    const double* __restrict dsc_i = v.ret_dev_scale + i0;
    const double* __restrict dsc_j = v.ret_dev_scale + j0;
    const double* __restrict ig_i = v.inv_shear_Pa + i0;
    const double* __restrict ig_j = v.inv_shear_Pa + j0;
    const double* __restrict sxx_i = v.sxx + i0;
    const double* __restrict sxx_j = v.sxx + j0;
    const double* __restrict syy_i = v.syy + i0;
    const double* __restrict syy_j = v.syy + j0;
    const double* __restrict sxy_i = v.sxy + i0;
    const double* __restrict sxy_j = v.sxy + j0;
    const double* __restrict szz_i = v.szz + i0;
    const double* __restrict szz_j = v.szz + j0;
    const std::uint8_t* __restrict state = v.state + k0;
    const double* __restrict q_i = v.q_i + k0;
    const double* __restrict q_j = v.q_j + k0;
    const double* __restrict pnx = v.nx + k0;
    const double* __restrict pny = v.ny + k0;
    const double* __restrict ratio = v.compression_tension_ratio + k0;
    const double* __restrict sc = v.compressive_strength_Pa + k0;
    double* __restrict sigma = v.sigma + k0;
    double* __restrict tau = v.tau + k0;
    double* __restrict fx = v.fx + k0;
    double* __restrict fy = v.fy + k0;
    double* __restrict tq_i = v.torque_i + k0;
    double* __restrict tq_j = v.torque_j + k0;
    std::uint8_t* __restrict finish = v.needs_finish + k0;
    const std::uint8_t* __restrict deferred = v.deferred_fracture + k0;
    CERMET_IVDEP
    for (std::uint32_t t = 0; t < len; ++t) {
      const bool linked = state[t] == kLinked;
      const double qi = q_i[t], qj = q_j[t];
      double sg = sigma[t], tu = tau[t];
      if constexpr (Plastic) {
        // Each side takes its automaton's return; the pair force is the series (compliance-
        // weighted) combination: with one side relaxing plastically at fixed pair length, the
        // common force drops by that side's share of the compliance q/G. The dissipation is
        // booked by the automata (σ:Δε_p), docs/theory/plastic-dissipation.md.
        // Every operand loaded unconditionally (stale return factors of elastic automata are
        // finite and discarded by the selects): no masked loads, one vector width.
        const bool yi = yld_i[t] != 0, yj = yld_j[t] != 0;
        const double ci = cen_i[t], cj = cen_j[t];
        const double csi = ccs_i[t], csj = ccs_j[t], dsi = dsc_i[t], dsj = dsc_j[t];
        const double si = yi ? ci * csi + (sg - ci) * dsi : sg;
        const double ti = yi ? tu * dsi : tu;
        const double sj = yj ? cj * csj + (sg - cj) * dsj : sg;
        const double tj = yj ? tu * dsj : tu;
        const double wi = qi * ig_i[t], wj = qj * ig_j[t];
        const double inv = 1.0 / (wi + wj);
        const bool corrected = linked & (yi | yj);
        sg = corrected ? (wi * si + wj * sj) * inv : sg;
        tu = corrected ? (wi * ti + wj * tj) * inv : tu;
      }
      bool breaks = false;
      if constexpr (Fracture) {
        // Contact-point tensor interpolated between the automata.
        const double f = qi / (qi + qj);
        const mixture::PlaneStress3 c{sxx_i[t] + (sxx_j[t] - sxx_i[t]) * f,
                                      syy_i[t] + (syy_j[t] - syy_i[t]) * f,
                                      sxy_i[t] + (sxy_j[t] - sxy_i[t]) * f,
                                      PlaneStrain ? szz_i[t] + (szz_j[t] - szz_i[t]) * f : 0.0};
        breaks = linked & (deferred[t] == 0) & mixture::drucker_prager_exceeded(c, ratio[t], sc[t]);
      }
      finish[t] = (!linked | breaks) ? 1 : 0;
      sigma[t] = sg;
      tau[t] = tu;
      const double nx = pnx[t], ny = pny[t];
      fx[t] = S * (sg * nx - tu * ny);
      fy[t] = S * (sg * ny + tu * nx);
      if constexpr (Rotation) {
        tq_i[t] = qi * S * tu;
        tq_j[t] = qj * S * tu;
      }
    }
  }
}
#define CERMET_BOND_FORCES(P, F, R, S)                                               \
  template void linked_bond_forces<P, F, R, S>(const BondForceView&, const PairRun*, \
                                               const PairRun*);
#define CERMET_BOND_FORCES_S(P, F, R) \
  CERMET_BOND_FORCES(P, F, R, false)  \
  CERMET_BOND_FORCES(P, F, R, true)
#define CERMET_BOND_FORCES_R(P, F)  \
  CERMET_BOND_FORCES_S(P, F, false) \
  CERMET_BOND_FORCES_S(P, F, true)
CERMET_BOND_FORCES_R(false, false)
CERMET_BOND_FORCES_R(false, true)
CERMET_BOND_FORCES_R(true, false)
CERMET_BOND_FORCES_R(true, true)
#undef CERMET_BOND_FORCES_R
#undef CERMET_BOND_FORCES_S
#undef CERMET_BOND_FORCES

}  // namespace cermet::mca::stages
