#include "cermet/mca/interface_metrics.hpp"

#include "cermet/mixture/stress_measures.hpp"

namespace cermet::mca {

std::vector<double> automaton_stress_intensity_Pa(const Model& m) {
  const auto& a = m.automata;
  std::vector<double> s(a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    s[i] = mixture::stress_intensity({a.sxx[i], a.syy[i], a.sxy[i], a.szz[i]});
  return s;
}

mixture::GridField automaton_stress_field(const Model& m, const mixture::GradientRegion& region) {
  // Reference centres: the phase map is the material in its reference configuration, and so are
  // the FE's small-strain field and the paths; the value of an automaton stays with its material
  // (at 3.5° the strains are about 1 %).
  const double d = m.geometry().size_m;
  return mixture::grid_field_from_points(
      m.automata.ref_x, m.automata.ref_y, automaton_stress_intensity_Pa(m),
      mixture::hexagonal_neighbour_distance(d), d, mixture::pixel_centre_grid(m.phase_map, region));
}

nlohmann::json interface_gradient_metrics(const Model& m,
                                          const scene::InterfaceMetricSettings& metric,
                                          const mixture::GradientRegion& region) {
  const mixture::GridField field = automaton_stress_field(m, region);
  return mixture::to_json(mixture::interface_gradient(
      m.phase_map, field, scene::gradient_settings(metric, field.resolution_m), region));
}

}  // namespace cermet::mca
