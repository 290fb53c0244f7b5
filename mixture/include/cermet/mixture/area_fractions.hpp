#pragma once
// What a phase map is made of, as area fractions of its solid (non-void) area — the numbers every
// program echoes about a map (structure summary and picture, pipeline RVE window, FE summary), so
// that "binder" and "TiC" mean the same everywhere:
//   pure_binder    = binder pixels (c = 0; nano content does not count) / solid pixels,
//   transition     = graded-zone pixels (0 < c < 1) / solid pixels,
//   tic_particles  = mesoparticle and secondary TiC pixels (c = 1) / solid pixels,
//   tic_equivalent = Σ c over solid pixels / solid pixels   (= PhaseMap::tic_area_fraction()).
// On a map without pores "solid" is every pixel. docs/theory/graded-zones.md §5.
#include <nlohmann/json.hpp>

#include "cermet/mixture/phase_map.hpp"

namespace cermet::mixture {

struct AreaFractions {
  double pure_binder = 0, transition = 0, tic_particles = 0, tic_equivalent = 0;
  double void_fraction = 0;  ///< void pixels / all pixels (the only one over all pixels)
};

AreaFractions area_fractions(const PhaseMap& map);
nlohmann::json to_json(const AreaFractions& f);

}  // namespace cermet::mixture
