#include "cermet/mca/stability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cermet/io/errors.hpp"

namespace cermet::mca {

double rotational_limit_safety(const Model& model) {
  const auto& a = model.automata;
  const auto& p = model.pairs;
  const double S = model.geometry().contact_length_m(), d = model.geometry().size_m;
  double omega2_max = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    double row_sum = 0;  // Σ H·S·d over the linked faces
    for (std::uint32_t sl = a.slot_begin[i]; sl < a.slot_begin[i + 1]; ++sl) {
      const std::uint32_t k = a.slots[sl] & kSlotIndexMask;
      if (p.state[k] != std::uint8_t(PairState::Linked)) continue;
      const double gi = model.materials[a.material[p.i[k]]].shear_modulus_Pa;
      const double gj = model.materials[a.material[p.j[k]]].shear_modulus_Pa;
      row_sum += 2.0 * gi * gj / (gi + gj) * S * d;
    }
    omega2_max = std::max(omega2_max, row_sum * a.inv_inertia[i]);
  }
  if (!(omega2_max > 0)) return kMaxSafety / kStabilityMargin;  // no spring: no spin mode
  // Δt = k·d/c and ω·Δt = 2.
  return 2.0 * model.time_step_wave_speed_m_per_s() / (d * std::sqrt(omega2_max));
}

double accepted_safety(const Model& model) {
  return std::min(kMaxSafety, kStabilityMargin * rotational_limit_safety(model));
}

void check_time_step_safety(const Model& model, double safety, const std::string& origin) {
  const double limit = rotational_limit_safety(model), accepted = accepted_safety(model);
  if (safety <= accepted) return;
  char what[256], range[160];
  std::snprintf(what, sizeof what,
                "%.4g is above the stable time step of these materials: the spin mode's limit is "
                "k = %.4g (docs/theory/integration.md section 2), a scene may use %.2g of it",
                safety, limit, kStabilityMargin);
  std::snprintf(range, sizeof range, "(0, %.4g] for these materials", accepted);
  throw io::InputError(io::input_message(origin, "mca.time_step_safety", what, range));
}

void check_plane_strain_poisson(const mixture::MaterialLaw& law, scene::PlaneModel plane,
                                const std::string& binder_file, const std::string& ceramic_file) {
  if (plane != scene::PlaneModel::PlaneStrain) return;
  const auto check = [](const mixture::Material& m, const std::string& file) {
    if (m.poisson_ratio <= kMaxPlaneStrainPoisson) return;
    char what[320], range[96];
    std::snprintf(what, sizeof what,
                  "%.4g is near-incompressible for plane strain: loaded plane-strain lattices "
                  "blew up from nu = 0.40 (docs/theory/integration.md section 2)",
                  m.poisson_ratio);
    std::snprintf(range, sizeof range, "(-1, %.2f] in plane strain, (-1, 0.5) in plane stress",
                  kMaxPlaneStrainPoisson);
    throw io::InputError(io::input_message(file, "material.poisson_ratio", what, range));
  };
  check(law.binder, binder_file);
  check(law.ceramic, ceramic_file);
}

}  // namespace cermet::mca
