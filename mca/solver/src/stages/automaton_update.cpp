// The automata's stress update and return map (automaton_update.hpp).
#include "automaton_update.hpp"

#include "cermet/mixture/j2_return.hpp"

namespace cermet::mca::stages {

template <bool Plastic, bool Fracture, bool PlaneStrain>
void update_automata(const AutomatonUpdateView& view, std::size_t begin, std::size_t end) {
  // A local copy: the return-map call would otherwise make GCC reload the pointers per automaton.
  const AutomatonUpdateView v = view;
  for (std::size_t i = begin; i < end; ++i) {
    const KernelMaterial& mi = v.materials[v.material[i]];
    v.mean_stress[i] += v.mean_increment[i];
    if constexpr (PlaneStrain) v.szz[i] += mi.mean_coupling * v.mean_increment[i];
    mixture::PlaneStress3 t{v.sxx[i], v.syy[i], v.sxy[i], PlaneStrain ? v.szz[i] : 0.0};
    v.yielded[i] = 0;
    if constexpr (Plastic) {
      if (mi.plastic && !v.failed[i] &&
          mixture::may_yield(t, v.eq_plastic_strain[i], mi.j2, !PlaneStrain)) {
        const mixture::ReturnMapResult r =
            PlaneStrain ? mixture::radial_return_3d(t, v.eq_plastic_strain[i], mi.j2)
                        : mixture::plane_stress_return(t, v.eq_plastic_strain[i], mi.j2);
        if (r.yielded) {
          v.yielded[i] = 1;
          v.ret_centre[i] = r.centre;
          v.ret_centre_scale[i] = r.centre_scale;
          v.ret_dev_scale[i] = r.deviator_scale;
          t = mixture::apply_return(t, r, !PlaneStrain);
          if constexpr (PlaneStrain) {
            v.szz[i] = t.zz;
          } else {
            // The in-plane mean relaxes with the centre mode: the tracked σ_mean, a state of the
            // ledger's many-body energy only (the forces use its increments), relaxes by the
            // same factor. Subtracting the tensor's drop instead over-corrects where σ_mean is
            // not (2/3)·centre (missing faces, cylinder contacts) and let the stored energy grow
            // with each return (docs/theory/plastic-dissipation.md §3).
            v.mean_stress[i] *= r.centre_scale;
          }
          const double dep = r.plastic_strain_increment;
          v.eq_plastic_strain[i] += dep;
          // Dissipation of the step, Ω·σ:Δε_p with the returned stress; for both returns
          // σ:Δε_p = σ_int·Δε̄_p exactly, a product of two non-negative numbers, so the
          // per-automaton sum never decreases (docs/theory/plastic-dissipation.md §2).
          v.plastic_work[i] += v.area_m2 * r.final_intensity * dep;
          // End of the response function: the automaton loses its bonds — a fracture effect:
          // with fracture off it hardens on past ε_u (no bond ever breaks).
          if constexpr (Fracture)
            if (v.eq_plastic_strain[i] + r.final_intensity / mi.youngs_modulus_Pa >=
                mi.ultimate_strain)
              v.failed[i] = 1;
        }
      }
    }
    v.sxx[i] = t.xx;
    v.syy[i] = t.yy;
    v.sxy[i] = t.xy;
  }
}

#define CERMET_AUTOMATON_UPDATE(P, F, S) \
  template void update_automata<P, F, S>(const AutomatonUpdateView&, std::size_t, std::size_t);
CERMET_AUTOMATON_UPDATE(false, false, false)
CERMET_AUTOMATON_UPDATE(false, false, true)
CERMET_AUTOMATON_UPDATE(false, true, false)
CERMET_AUTOMATON_UPDATE(false, true, true)
CERMET_AUTOMATON_UPDATE(true, false, false)
CERMET_AUTOMATON_UPDATE(true, false, true)
CERMET_AUTOMATON_UPDATE(true, true, false)
CERMET_AUTOMATON_UPDATE(true, true, true)
#undef CERMET_AUTOMATON_UPDATE

}  // namespace cermet::mca::stages
