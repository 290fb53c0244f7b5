#pragma once
// Where and how far the interface-gradient operator looks in a bending specimen
// (docs/theory/interface-gradient.md §3): the keys both solvers and their comparison read, the
// central region they build from them, and the operator settings for a derivative length h.
#include <nlohmann/json.hpp>

#include "cermet/io/parameters.hpp"
#include "cermet/mixture/gradient_region.hpp"
#include "cermet/scene/specimen.hpp"

namespace cermet::mixture {
struct InterfaceGradientSettings;  // cermet/mixture/interface_gradient.hpp
}

namespace cermet::scene {

struct InterfaceMetricSettings {
  double half_width_m = 30e-6;   ///< paths lie within |x − W/2| ≤ this
  double clearance_m = 3e-6;     ///< and outside discs of cylinder radius + this
  double zone_width_m = 0.8e-6;  ///< the widest graded zone compared (one path length for all)
};

/// bending.metric_half_width_um, bending.metric_clearance_um, bending.metric_zone_width_um.
void declare_interface_metric_parameters(io::ParameterSchema& schema);
InterfaceMetricSettings read_interface_metric(const io::Parameters& params);

/// The central region of the specimen: |x − W/2| ≤ half width, outside discs of radius + clearance
/// around the supports at (W/2 ± L/2, −R_s) and the mandrel at (W/2, H + R_m) — the cylinders
/// touching the undeformed specimen, in the reference configuration every solver's field and the
/// phase map share.
mixture::GradientRegion bending_metric_region(const Specimen& specimen,
                                              const BendingFixture& fixture,
                                              const InterfaceMetricSettings& metric);

/// The operator's settings for derivative length h: paths from s = −h to s = zone width + h
/// (one derivative length into the particle and into pure binder, §2.3).
mixture::InterfaceGradientSettings gradient_settings(const InterfaceMetricSettings& metric,
                                                     double length_scale_m);

}  // namespace cermet::scene
