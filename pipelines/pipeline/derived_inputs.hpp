#pragma once
// Inputs one stage derives from another's outputs: the RVE window cut out of a phase map, the
// automaton centres the FE samples at, the effective material of the multiscale beam and the
// beam's geometry.
#include <array>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cermet/mixture/material.hpp"
#include "cermet/mixture/phase_map.hpp"
#include "cermet/scene/specimen.hpp"

namespace cermet::pipeline {

/// Pixels of the window x0, y0, width, height (μm) in a map of this pixel size, rounded to
/// whole pixels: {ix0, iy0, nx, ny}.
std::array<int, 4> window_pixels(double pixel_size_m, const std::array<double, 4>& window_um);

/// The window of `map` as a map of its own (generator record extended by the window).
mixture::PhaseMap crop_phase_map(const mixture::PhaseMap& map,
                                 const std::array<double, 4>& window_um);

/// Writes x_um, y_um of every automaton's reference centre from the MCA's
/// stress_at_comparison_angle.csv (the FE is small-strain: its field lives on the undeformed body).
void write_sample_points(const std::filesystem::path& mca_state_csv,
                         const std::filesystem::path& points_csv);

/// Isotropic elastic constants of the homogeneous beam from the FE RVE's effective stiffness:
/// E and ν from the in-plane compliance along x (E' = 1/S11, ν' = −S12/S11, converted back to
/// 3D constants in plane strain), and how far the RVE is from isotropy (C66 against E/(2(1+ν))).
struct EffectiveElasticity {
  double youngs_modulus_Pa = 0, poisson_ratio = 0;
  double shear_modulus_rve_Pa = 0, shear_modulus_isotropic_Pa = 0;
  double ceramic_area_fraction = 0;
};
EffectiveElasticity effective_elasticity(const nlohmann::json& fe_rve_summary,
                                         scene::PlaneModel plane);

/// A material file (mixture::read_material format) for the effective medium: the elastic
/// constants above, density mixed by area fraction, the binder's plastic and strength values
/// (the multiscale beam is elastic: effects.plasticity = false; they only keep the record valid).
std::string effective_material_ini(const EffectiveElasticity& e, const mixture::Material& binder,
                                   const mixture::Material& ceramic);

/// The homogeneous FE beam: height (the MCA specimen's effective height or the nominal one), a
/// pixel that divides it into whole rows of about 1 μm, and the width rounded to whole pixels.
struct BeamGeometry {
  double width_m = 0, height_m = 0, pixel_m = 0;
  int mca_rows = 0;
};
BeamGeometry multiscale_beam(const scene::Specimen& specimen, double automaton_size_m,
                             bool mca_effective_height);

}  // namespace cermet::pipeline
