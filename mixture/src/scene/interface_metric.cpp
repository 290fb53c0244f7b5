#include "cermet/scene/interface_metric.hpp"

#include "cermet/mixture/interface_gradient.hpp"

namespace cermet::scene {

void declare_interface_metric_parameters(io::ParameterSchema& s) {
  s.real("bending.metric_half_width_um", 30.0, 0.0, 1e5, "um",
         "Interface-gradient paths: |x - W/2| below this (central part, Fig. 8)", true);
  s.real("bending.metric_clearance_um", 3.0, 0.0, 1e5, "um",
         "Interface-gradient paths stay outside cylinder radius + this around the supports and "
         "the mandrel");
  s.real("bending.metric_zone_width_um", 0.8, 0.0, 1e3, "um",
         "Interface-gradient paths run from one derivative length inside the c = 1 surface to "
         "this plus one derivative length outside: the widest graded zone compared, the same "
         "for narrow and wide");
}

InterfaceMetricSettings read_interface_metric(const io::Parameters& p) {
  InterfaceMetricSettings m;
  m.half_width_m = p.real("bending.metric_half_width_um") * 1e-6;
  m.clearance_m = p.real("bending.metric_clearance_um") * 1e-6;
  m.zone_width_m = p.real("bending.metric_zone_width_um") * 1e-6;
  return m;
}

mixture::GradientRegion bending_metric_region(const Specimen& sp, const BendingFixture& b,
                                              const InterfaceMetricSettings& m) {
  const double xc = 0.5 * sp.width_m;
  mixture::GradientRegion r;
  r.x_min_m = xc - m.half_width_m;
  r.x_max_m = xc + m.half_width_m;
  for (double side : {-1.0, 1.0})
    r.excluded.push_back(
        {xc + side * 0.5 * b.span_m, -b.support_radius_m, b.support_radius_m + m.clearance_m});
  r.excluded.push_back({xc, sp.height_m + b.mandrel_radius_m, b.mandrel_radius_m + m.clearance_m});
  return r;
}

mixture::InterfaceGradientSettings gradient_settings(const InterfaceMetricSettings& m, double h) {
  mixture::InterfaceGradientSettings s;
  s.length_scale_m = h;
  s.inside_m = h;
  s.outside_m = h;
  s.zone_width_m = m.zone_width_m;
  return s;
}

}  // namespace cermet::scene
