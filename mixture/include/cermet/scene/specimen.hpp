#pragma once
#include <cmath>
// Scene geometry shared by the structure generator, the MCA solver and the FE module, so that
// all three read the same keys: the specimen, the 2D model (plane stress / plane strain) and the
// three-point-bending fixture (docs/theory/bending-test.md §1). Lengths are stored in SI (metres).
#include <string>

#include <nlohmann/json.hpp>

#include "cermet/io/parameters.hpp"

namespace cermet::scene {

enum class PlaneModel { PlaneStress, PlaneStrain };
const char* to_string(PlaneModel m);

struct Specimen {
  double width_m = 130e-6;                     ///< length along x
  double height_m = 24e-6;                     ///< along y
  PlaneModel plane = PlaneModel::PlaneStress;  ///< the TiC–NiCr papers use plane stress
};

/// Three-point bending (docs/theory/bending-test.md §1). The paper gives neither span nor radii:
/// defaults span 120 μm, radii 5 μm, frictionless — scene keys, echoed in every output.
struct BendingFixture {
  double span_m = 120e-6;
  double support_radius_m = 5e-6;
  double mandrel_radius_m = 5e-6;
  double velocity_m_per_s = 0.4;      ///< mandrel speed V_load (paper: 0.4 m/s)
  double ramp_time_s = 0.0;           ///< smooth ramp from rest (0: none); reported
  double friction_coefficient = 0.0;  ///< Coulomb friction at the cylinders
  double comparison_angle_deg = 3.5;  ///< pre-fracture angle of the MCA–FE comparison (Fig. 8)

  /// Bending angle from the mandrel deflection f: α = 2·arctan(2f/L).
  double bending_angle_rad(double deflection_m) const;
  /// Inverse of bending_angle_rad.
  double deflection_m(double bending_angle_rad) const;
  /// Flexural stress σ_f = 3·F·L/(2·b·h²), F the mandrel force per unit thickness (b = 1).
  double flexural_stress_Pa(double force_per_thickness_N_per_m, double height_m) const;
};

void declare_specimen_parameters(io::ParameterSchema& schema);
Specimen read_specimen(const io::Parameters& params);

void declare_bending_parameters(io::ParameterSchema& schema);
/// The load points' law (bending.load_contact and its constants; docs/theory/load-points.md), read
/// by both solvers so that they push the specimen alike.
void declare_load_contact_parameters(io::ParameterSchema& schema);

/// The weight of the load patch, ψ(s) = cos²(πs/2) for |s| < 1, 0 outside (s = t/w): C1, its
/// integral over t is w, its full width at half weight w (docs/theory/load-points.md §2).
inline double load_patch_weight(double s) {
  if (!(s > -1.0 && s < 1.0)) return 0.0;
  const double c = std::cos(1.5707963267948966 * s);
  return c * c;
}
/// Checks the fixture fits the specimen (span < width, radii > 0); throws io::InputError.
BendingFixture read_bending(const io::Parameters& params, const Specimen& specimen);

nlohmann::json to_json(const Specimen& s);
nlohmann::json to_json(const BendingFixture& b);

}  // namespace cermet::scene
