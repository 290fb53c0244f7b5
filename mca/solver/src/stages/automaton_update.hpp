#pragma once
// The automata's stage of the fused sweep after their averaged stress (docs/theory/plasticity.md,
// plastic-dissipation.md): the mean-stress increment joins σ_mean (and σ_zz in plane strain), the
// Wilkins radial return of the yielded automata (plane stress or 3D), their plastic work, and
// the end of the response function at the ultimate strain.
#include <cstddef>
#include <cstdint>

#include "cermet/mca/kernel_material.hpp"

namespace cermet::mca::stages {

struct AutomatonUpdateView {
  const KernelMaterial* materials;
  const std::uint16_t* material;
  const double* mean_increment;  ///< this step's Δσ_mean
  double *mean_stress, *sxx, *syy, *sxy, *szz;
  double* eq_plastic_strain;  ///< ε̄_p
  double* plastic_work;       ///< Ω·Σσ:Δε_p (J/m)
  /// The return of this step, read by the bond forces' plastic side corrections.
  std::uint8_t* yielded;
  double *ret_centre, *ret_centre_scale, *ret_dev_scale;
  std::uint8_t* failed;  ///< 1: reached the ultimate strain this step (its bonds break)
  double area_m2;        ///< Ω
};

/// Automata [begin, end): the in-plane tensors hold the elastic trial (averaged stress).
template <bool Plastic, bool Fracture, bool PlaneStrain>
void update_automata(const AutomatonUpdateView& v, std::size_t begin, std::size_t end);

}  // namespace cermet::mca::stages
