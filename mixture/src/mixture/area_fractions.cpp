#include "cermet/mixture/area_fractions.hpp"

namespace cermet::mixture {

AreaFractions area_fractions(const PhaseMap& map) {
  const std::vector<std::size_t> counts = map.phase_counts();
  const std::size_t solid = map.size() - counts[int(Phase::Void)];
  AreaFractions f;
  f.void_fraction = map.size() ? double(counts[int(Phase::Void)]) / double(map.size()) : 0.0;
  if (!solid) return f;
  const auto share = [&](std::size_t n) { return double(n) / double(solid); };
  f.pure_binder = share(counts[int(Phase::Binder)]);
  f.transition = share(counts[int(Phase::Transition)]);
  f.tic_particles = share(counts[int(Phase::TiC)] + counts[int(Phase::TiCSecondary)]);
  f.tic_equivalent = map.tic_area_fraction();
  return f;
}

nlohmann::json to_json(const AreaFractions& f) {
  return {{"basis", "solid (non-void) area"},   {"pure_binder", f.pure_binder},
          {"transition", f.transition},         {"tic_particles", f.tic_particles},
          {"tic_equivalent", f.tic_equivalent}, {"void_of_all_pixels", f.void_fraction}};
}

}  // namespace cermet::mixture
