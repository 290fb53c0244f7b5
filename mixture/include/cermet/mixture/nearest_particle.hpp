#pragma once
// Distance from every pixel of a phase map to the nearest mesoparticle (TiC) pixel, with that
// particle's id: an exact Euclidean distance transform (Felzenszwalb & Huttenlocher, "Distance
// transforms of sampled functions", Theory of Computing 8 (2012) 415–428), O(nx·ny).
// The structure generator uses it for transition zones and for where secondary particles go; the
// image import for the ids of secondary and transition pixels. The reverse transform (distance to
// the matrix) gives the depth inside a particle that a zone reaching into it needs.
#include <cstdint>
#include <vector>

#include "cermet/mixture/phase_map.hpp"

namespace cermet::mixture {

struct NearestParticleField {
  /// Squared distance between pixel centres, in pixels² (exact integers; 0 on TiC pixels;
  /// +infinity when the map has no TiC pixel).
  std::vector<double> distance2_px;
  /// particle_id of the nearest TiC pixel (−1 when there is none). Equidistant pixels of several
  /// particles: the one found first by the row-then-column sweep wins (deterministic).
  std::vector<std::int32_t> nearest_id;
};

/// `periodic`: distances wrap around the map edges (maps generated as a periodic window);
/// exact while the nearest TiC pixel is less than a map width (height) away.
NearestParticleField nearest_particle_field(const PhaseMap& map, bool periodic);

/// The same transform the other way round: squared pixel-centre distance (pixels²) from every
/// pixel to the nearest matrix pixel (binder or transition), +infinity when the map has none.
/// Inside a mesoparticle this is the depth below the surface it shares with the binder; voids,
/// secondary particles, a touching particle and (non-periodic) the map edge are not such a surface.
std::vector<double> distance2_to_matrix_px(const PhaseMap& map, bool periodic);

}  // namespace cermet::mixture
