#include "cermet/scene/specimen.hpp"

#include <cmath>

namespace cermet::scene {

const char* to_string(PlaneModel m) {
  return m == PlaneModel::PlaneStress ? "plane_stress" : "plane_strain";
}

double BendingFixture::bending_angle_rad(double f) const {
  return 2.0 * std::atan(2.0 * f / span_m);
}
double BendingFixture::deflection_m(double alpha) const {
  return 0.5 * span_m * std::tan(0.5 * alpha);
}
double BendingFixture::flexural_stress_Pa(double F, double h) const {
  return 3.0 * F * span_m / (2.0 * h * h);
}

void declare_specimen_parameters(io::ParameterSchema& s) {
  s.real("specimen.width_um", 130.0, 0.0, 1e5, "um", "Specimen length along x (paper: 130 um)",
         true);
  s.real("specimen.height_um", 24.0, 0.0, 1e5, "um", "Specimen height along y (paper: 24 um)",
         true);
  s.choice("specimen.plane", "plane_stress", {"plane_stress", "plane_strain"},
           "2D model: plane stress (the TiC-NiCr papers) or plane strain (sigma_zz tracked)");
}

Specimen read_specimen(const io::Parameters& p) {
  Specimen s;
  s.width_m = p.real("specimen.width_um") * 1e-6;
  s.height_m = p.real("specimen.height_um") * 1e-6;
  s.plane = p.text("specimen.plane") == "plane_stress" ? PlaneModel::PlaneStress
                                                       : PlaneModel::PlaneStrain;
  return s;
}

void declare_bending_parameters(io::ParameterSchema& s) {
  s.real("bending.span_um", 120.0, 0.0, 1e5, "um", "Distance between the support axes", true);
  s.real("bending.support_radius_um", 5.0, 0.0, 1e4, "um", "Radius of the support cylinders", true);
  s.real("bending.mandrel_radius_um", 5.0, 0.0, 1e4, "um", "Radius of the loading mandrel", true);
  s.real("bending.velocity_m_per_s", 0.4, 0.0, 1e3, "m/s", "Mandrel speed V_load (paper: 0.4)",
         true);
  s.real("bending.ramp_time_us", 0.0, 0.0, 1e6, "us",
         "Smooth (half-cosine) velocity ramp from rest; 0 = constant speed from contact");
  s.real("bending.friction", 0.0, 0.0, 10.0, "", "Coulomb friction coefficient at the cylinders");
  s.real("bending.comparison_angle_deg", 3.5, 0.0, 90.0, "deg",
         "Pre-fracture bending angle of the stress maps and the MCA-FE comparison (paper Fig. 8)",
         true);
}

void declare_load_contact_parameters(io::ParameterSchema& s) {
  s.choice("bending.load_contact", "patch", {"patch", "pad", "automaton_penalty"},
           "How the cylinders push the specimen: patch = a load patch of half-width "
           "bending.patch_half_width_um spreading the load over the surface with a cos^2 weight "
           "(MCA and FE alike); pad = a Winkler pad of bending.pad_stiffness_GPa_per_um on the "
           "faces of the surface automata; automaton_penalty = the previous rule (each overlapped "
           "automaton, a disc of radius d/2, pushed with its own face stiffness). With pad or "
           "automaton_penalty the FE uses its penalty contact with the cylinders");
  s.real("bending.patch_half_width_um", 3.0, 0.0, 1e3, "um",
         "Half-width w of the load patch (weight cos^2(pi s / 2w), full width at half weight w)",
         true);
  s.real("bending.patch_stiffness_GPa", 300.0, 0.0, 1e5, "GPa",
         "Normal stiffness of the load patch: force per unit thickness per penetration (N/m per "
         "m)",
         true);
  s.real("bending.pad_stiffness_GPa_per_um", 30.0, 0.0, 1e4, "GPa/um",
         "Winkler modulus of the cylinders' pads (bending.load_contact = pad; pressure per "
         "penetration, a layer of modulus E and thickness t: E/t)",
         true);
}

BendingFixture read_bending(const io::Parameters& p, const Specimen& sp) {
  BendingFixture b;
  b.span_m = p.real("bending.span_um") * 1e-6;
  b.support_radius_m = p.real("bending.support_radius_um") * 1e-6;
  b.mandrel_radius_m = p.real("bending.mandrel_radius_um") * 1e-6;
  b.velocity_m_per_s = p.real("bending.velocity_m_per_s");
  b.ramp_time_s = p.real("bending.ramp_time_us") * 1e-6;
  b.friction_coefficient = p.real("bending.friction");
  b.comparison_angle_deg = p.real("bending.comparison_angle_deg");
  if (!(b.span_m < sp.width_m))
    p.fail("bending.span_um", "the span does not fit on the specimen",
           "< specimen.width_um = " + std::to_string(sp.width_m * 1e6));
  return b;
}

nlohmann::json to_json(const Specimen& s) {
  return {{"width_um", s.width_m * 1e6},
          {"height_um", s.height_m * 1e6},
          {"plane", to_string(s.plane)}};
}

nlohmann::json to_json(const BendingFixture& b) {
  return {{"span_um", b.span_m * 1e6},
          {"support_radius_um", b.support_radius_m * 1e6},
          {"mandrel_radius_um", b.mandrel_radius_m * 1e6},
          {"velocity_m_per_s", b.velocity_m_per_s},
          {"ramp_time_us", b.ramp_time_s * 1e6},
          {"friction", b.friction_coefficient},
          {"comparison_angle_deg", b.comparison_angle_deg}};
}

}  // namespace cermet::scene
