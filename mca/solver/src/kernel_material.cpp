#include "cermet/mca/kernel_material.hpp"

#include <cmath>

namespace cermet::mca {

KernelMaterial make_kernel_material(const mixture::Material& m, scene::PlaneModel plane,
                                    double tic_fraction) {
  KernelMaterial k;
  const double E = m.youngs_modulus_Pa, nu = m.poisson_ratio;
  k.youngs_modulus_Pa = E;
  k.poisson_ratio = nu;
  k.shear_modulus_Pa = m.shear_modulus_Pa();
  k.inv_shear_modulus = 1.0 / k.shear_modulus_Pa;
  k.mean_coupling = 3.0 * nu / (1.0 + nu);
  const bool stress = plane == scene::PlaneModel::PlaneStress;
  k.mean_modulus_Pa = stress ? E / (3.0 * (1.0 - nu)) : m.bulk_modulus_Pa();
  // Uniaxial-strain modulus of a face pressed along its normal: E/(1−ν²) in plane stress,
  // K + 4G/3 in plane strain.
  k.contact_modulus_Pa = stress ? E / (1.0 - nu * nu) : m.p_wave_modulus_Pa();
  k.density_kg_per_m3 = m.density_kg_per_m3;
  k.plastic = !m.elastic_brittle();
  k.initial_yield_Pa = m.yield_stress_Pa;
  k.hardening_modulus_Pa = k.plastic ? m.hardening_modulus_Pa() : 0.0;
  k.ultimate_strain = m.ultimate_strain;
  k.tic_fraction = tic_fraction;
  k.sound_speed_m_per_s = m.sound_speed_m_per_s();
  k.j2 = mixture::j2_parameters_of(k);
  return k;
}

}  // namespace cermet::mca
