#pragma once
// The MCA's side of the interface-gradient operator (docs/theory/interface-gradient.md): the
// automata's stress intensities at their reference centres, interpolated onto the phase map's
// pixel grid (linear on the lattice triangles; resolution: the automaton size d), measured by
// the one operator with derivative length h = d. The FE module and the MCA–FE comparison call the
// same operator (cermet/mixture/interface_gradient.hpp) on their fields.
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/mca/model.hpp"
#include "cermet/mixture/interface_gradient.hpp"
#include "cermet/scene/interface_metric.hpp"

namespace cermet::mca {

/// σ_int of every automaton (Pa) in the current state.
std::vector<double> automaton_stress_intensity_Pa(const Model& model);

/// The automata's σ_int on the pixel grid of the model's phase map over the region's box.
mixture::GridField automaton_stress_field(const Model& model,
                                          const mixture::GradientRegion& region);

/// The operator on the automata's field of the model's phase map, h = d; its JSON record.
nlohmann::json interface_gradient_metrics(const Model& model,
                                          const scene::InterfaceMetricSettings& metric,
                                          const mixture::GradientRegion& region);

}  // namespace cermet::mca
