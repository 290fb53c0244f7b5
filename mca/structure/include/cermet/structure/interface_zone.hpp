#pragma once
// The "wide" interface (paper Fig. 4): a graded transition zone around every mesoparticle in which
// the TiC fraction c falls by the scene's profile c(s) from 1 at the zone's inner edge to 0 a width
// w further out. How the zone forms is the scene's interface.zone_placement
// (docs/theory/graded-zones.md):
//   outward: the zone grows from the original surface into the binder and adds TiC: binder
//     pixels at distance s from the surface take c = c(s); the particles keep every pixel.
//   dissolution: the zone forms by the particle dissolving into the binder melt, so TiC is
//     conserved particle by particle. Each particle's zone starts a depth a_i inside its original
//     surface (pixels at signed distance σ from it take c = c(σ + a_i), σ < 0 inside), with a_i in
//     [0, w] the unique depth at which the particle loses exactly what its zone gains in the
//     binder (a monotone bisection per particle; §2–§3 of the theory file). With a fixed profile
//     and width, conservation leaves no freedom for where the zone lies, so a_i is reported, not
//     asked for (≈ w·mean c on a flat surface, a little deeper on a convex one).
//
// In both: only binder pixels outside and mesoparticle pixels inside change; secondary particles,
// voids and transition pixels of an imported map keep their phase and c (a secondary particle in
// a zone stays a TiC inclusion). Where two zones meet, the nearest original surface decides which
// particle a binder pixel belongs to (its zone, its a_i); with one monotone profile and a_i = 0
// this is the larger c of the two zones, so c is continuous across the line where they meet.
//
// Distances are measured between pixel centres as the map resolves them: a binder pixel whose
// centre is at distance ρ from the centre of the nearest TiC pixel lies at s = ρ − h/2 from the
// surface (the surface runs halfway between pixel centres); a particle pixel at distance ρ from
// the nearest binder pixel lies ρ − h/2 below it.
#include <cstddef>
#include <optional>
#include <vector>

#include "cermet/mixture/phase_map.hpp"
#include "cermet/mixture/transition_profile.hpp"
#include "cermet/structure/structure_parameters.hpp"

namespace cermet::structure {

struct InterfaceReport {
  std::size_t transition_pixels = 0;
  double transition_tic_area_fraction = 0;  ///< Σ c over transition pixels / all pixels
  std::optional<ZonePlacement> placement;   ///< how the zones formed (unset: none drawn)
  /// Dissolution only: over the particles that have a zone, the depth a_i / w of the zone's
  /// inner edge below the original surface, and the largest |Σ c after − Σ c before| of one
  /// particle's pixels in pixels (from the stored float c).
  std::size_t zoned_particles = 0;
  double inner_fraction_mean = 0, inner_fraction_min = 0, inner_fraction_max = 0;
  double largest_imbalance_px = 0;
  std::vector<double> zone_depth_m;  ///< a_i by particle id (dissolution; 0 without a zone)
};

/// Turns binder pixels (and, by dissolution, mesoparticle pixels) into transition pixels by the
/// rules above; transition pixels carry the id of the particle they belong to.
InterfaceReport apply_wide_interface(mixture::PhaseMap& map,
                                     const mixture::TransitionProfile& profile, bool periodic,
                                     ZonePlacement placement);

/// Distance of a pixel centre from the nearest particle surface for a squared pixel-centre
/// distance to the nearest TiC pixel (the rule above), in metres.
double distance_from_surface_m(double distance2_px, double pixel_size_m);

}  // namespace cermet::structure
