#include "cermet/structure/generator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cermet/mixture/area_fractions.hpp"
#include "cermet/structure/rasterize.hpp"
#include "number_text.hpp"

namespace cermet::structure {

using mixture::Phase;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kPi = 3.14159265358979323846;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// {count, mean, std, min, max} of values scaled by `scale` (std: population).
nlohmann::json statistics(const std::vector<double>& v, double scale) {
  if (v.empty()) return {{"count", 0}};
  double sum = 0, sum_sq = 0;
  for (double x : v) sum += x * scale, sum_sq += x * scale * x * scale;
  const double mean = sum / double(v.size());
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return {{"count", v.size()},
          {"mean", mean},
          {"std", std::sqrt(std::max(0.0, sum_sq / double(v.size()) - mean * mean))},
          {"min", *lo * scale},
          {"max", *hi * scale}};
}

}  // namespace

double particle_area_fraction(const mixture::PhaseMap& map) {
  const auto counts = map.phase_counts();
  const std::size_t solid = map.size() - counts[int(Phase::Void)];
  return solid ? double(counts[int(Phase::TiC)] + counts[int(Phase::TiCSecondary)]) / double(solid)
               : 0.0;
}

StructureReport treat_structure(mixture::PhaseMap& map, const std::vector<Point>& centres,
                                const StructureParameters& params, bool periodic) {
  StructureReport r;
  r.target_fraction = params.packing.tic_fraction;
  auto t0 = Clock::now();
  r.modified_layer =
      apply_modified_layer(map, centres, params.modified_layer, periodic, params.packing.seed);
  r.times.modified_layer_s = seconds_since(t0);
  t0 = Clock::now();
  r.particle_fraction_before_zones = particle_area_fraction(map);
  if (params.interface.kind == InterfaceKind::Wide)
    r.interface = apply_wide_interface(map, *params.interface.profile, periodic,
                                       params.interface.zone_placement);
  r.times.interface_s = seconds_since(t0);
  t0 = Clock::now();
  if (params.nano.content > 0)
    r.nano = apply_nano_field(map, params.nano, params.modified_layer.surface);
  r.times.nano_s = seconds_since(t0);
  return r;
}

GeneratedStructure generate_structure(const StructureParameters& params) {
  const PackingParameters& pk = params.packing;
  const double h = pk.pixel_size_m;
  // Pack in a box of whole pixels, so that the periodic wrap of the map matches the packing's.
  const double box_w = pixel_count(params.specimen.width_m, h) * h;
  const double box_h = pixel_count(params.specimen.height_m, h) * h;
  GeneratedStructure g;
  auto t0 = Clock::now();
  g.packing = pack_particles(pk, box_w, box_h);
  const double packing_s = seconds_since(t0);
  t0 = Clock::now();
  g.map = rasterize(g.packing, h);
  const double rasterize_s = seconds_since(t0);

  const double achieved = particle_area_fraction(g.map);
  if (std::abs(achieved - pk.tic_fraction) > kFractionTolerance)
    throw InfeasibleInput(
        "structure.tic_fraction",
        "reached " + number_text(achieved) + " instead of " + number_text(pk.tic_fraction) +
            " (the specimen holds too few particles of this size)",
        "a target the specimen can hold within " + number_text(kFractionTolerance));

  std::vector<Point> centres;
  for (const Particle& p : g.packing.particles) centres.push_back({p.x_m, p.y_m});
  g.report = treat_structure(g.map, centres, params, /*periodic=*/true);
  g.report.times.packing_s = packing_s;
  g.report.times.rasterize_s = rasterize_s;
  PackingReport& pr = g.report.packing;
  pr.packed = true;
  pr.area_fraction = g.packing.area_fraction;
  pr.exclusion_fraction = g.packing.exclusion_fraction;
  pr.growth_stages = g.packing.growth_stages;
  pr.sweeps = g.packing.sweeps;
  for (const Particle& p : g.packing.particles) pr.diameters_m.push_back(p.diameter_m);
  g.map.seed = pk.seed;
  g.map.generator = {{"source", "packing"}, {"periodic", true}};
  return g;
}

nlohmann::json StructureReport::to_json(const mixture::PhaseMap& map) const {
  const auto counts = map.phase_counts();
  const double h = map.pixel_size_m;
  // Equivalent diameters of the mesoparticles as drawn (after any dissolution).
  std::vector<std::size_t> pixels;
  for (std::size_t k = 0; k < map.size(); ++k) {
    const std::int32_t id = map.particle_id[k];
    if (map.phase[k] != std::uint8_t(Phase::TiC) || id < 0) continue;
    if (std::size_t(id) >= pixels.size()) pixels.resize(std::size_t(id) + 1, 0);
    ++pixels[id];
  }
  std::vector<double> measured;
  for (std::size_t n : pixels)
    if (n) measured.push_back(2.0 * std::sqrt(double(n) * h * h / kPi));

  nlohmann::json j;
  // "achieved" is what the target refers to: the particles as packed (after the modified layer,
  // which conserves them pixel for pixel), before zones turn parts of them into transition.
  // An imported map has no target: the fraction is what the image holds.
  j["tic_fraction"] = {{"achieved", particle_fraction_before_zones},
                       {"with_transition_zones", map.tic_area_fraction()}};
  if (packing.packed)
    j["tic_fraction"]["target"] = target_fraction;
  else
    j["tic_fraction"]["source"] = "imported";
  // Pixel share of every phase over all pixels (void included): what the map holds, packed or
  // imported, before anything is derived from it.
  nlohmann::json shares = nlohmann::json::object();
  for (int p = 0; p < mixture::kPhaseCount; ++p)
    shares[mixture::to_string(Phase(p))] =
        map.size() ? double(counts[std::size_t(p)]) / double(map.size()) : 0.0;
  j["phase_fractions"] = shares;
  j["area_fractions"] = mixture::to_json(mixture::area_fractions(map));
  j["particles"] = {{"count", measured.size()},
                    {"measured_diameter_um", statistics(measured, 1e6)}};
  if (packing.packed) {
    j["particles"]["diameter_um"] = statistics(packing.diameters_m, 1e6);
    j["packing"] = {{"periodic", true},
                    {"area_fraction", packing.area_fraction},
                    {"exclusion_fraction", packing.exclusion_fraction},
                    {"growth_stages", packing.growth_stages},
                    {"relaxation_sweeps", packing.sweeps}};
  }
  const std::size_t secondary_px = counts[int(Phase::TiCSecondary)];
  j["modified_layer"] = {{"treated_particles", modified_layer.treated_particles},
                         {"dissolved_pixels", modified_layer.dissolved_pixels},
                         {"dissolved_fraction", modified_layer.dissolved_fraction()},
                         {"secondary_particles", modified_layer.secondary_particles},
                         {"secondary_pixels", secondary_px},
                         {"mean_secondary_diameter_um",
                          modified_layer.secondary_particles
                              ? 2.0 *
                                    std::sqrt(double(secondary_px) /
                                              modified_layer.secondary_particles * h * h / kPi) *
                                    1e6
                              : 0.0}};
  j["interface"] = {{"transition_pixels", interface.transition_pixels},
                    {"transition_tic_area_fraction", interface.transition_tic_area_fraction}};
  // Only when zones were drawn: a narrow interface has no placement.
  if (interface.placement) j["interface"]["zone_placement"] = to_string(*interface.placement);
  if (interface.placement == ZonePlacement::Dissolution)
    j["interface"]["dissolution"] = {
        {"zoned_particles", interface.zoned_particles},
        {"zone_depth_over_width",
         {{"mean", interface.inner_fraction_mean},
          {"min", interface.inner_fraction_min},
          {"max", interface.inner_fraction_max}}},
        {"largest_particle_tic_imbalance_px", interface.largest_imbalance_px}};
  j["nano"] = {{"max_content", nano.max_content},
               {"mean_binder_content", nano.mean_binder_content}};
  nlohmann::json phases;
  for (int p = 0; p < mixture::kPhaseCount; ++p) phases[mixture::to_string(Phase(p))] = counts[p];
  j["phase_pixels"] = phases;
  j["map"] = {{"nx", map.nx},
              {"ny", map.ny},
              {"pixel_size_um", h * 1e6},
              {"width_um", map.width_m() * 1e6},
              {"height_um", map.height_m() * 1e6}};
  j["stage_times_s"] = {{"packing", times.packing_s},
                        {"rasterize", times.rasterize_s},
                        {"modified_layer", times.modified_layer_s},
                        {"interface", times.interface_s},
                        {"nano", times.nano_s},
                        {"total", times.total_s()}};
  return j;
}

}  // namespace cermet::structure
