#include "pipeline/config.hpp"

#include <algorithm>
#include <sstream>

#include "cermet/scene/interface_metric.hpp"
#include "cermet/scene/specimen.hpp"

namespace cermet::pipeline {

const std::vector<std::string>& stage_order() {
  static const std::vector<std::string> order = {"mixture", "structure", "mca",
                                                 "fe",      "compare",   "report"};
  return order;
}

std::vector<std::string> stage_needs(const std::string& stage) {
  if (stage == "mca") return {"structure"};
  // The FE samples σ_int at the MCA automaton centres and builds the multiscale beam to the MCA
  // specimen's effective height.
  if (stage == "fe") return {"structure", "mca"};
  if (stage == "compare") return {"mca", "fe"};
  return {};  // mixture, structure; the report shows what the other stages left
}

bool Config::listed(const std::string& stage) const {
  return std::find(stages.begin(), stages.end(), stage) != stages.end();
}

void declare_pipeline_keys(io::ParameterSchema& s) {
  s.text("pipeline.stages", "mixture, structure, mca, fe, compare, report",
         "Stages to run, in any order (they run in data-flow order): mixture, structure, mca, "
         "fe, compare, report");
  s.text("pipeline.interfaces", "narrow, wide",
         "Interface kinds compared (each a structure, MCA and FE run): narrow, wide or both");
  s.boolean("pipeline.rve", true,
            "RVE comparison: MCA uniaxial run on the window rve.window_um against the FE "
            "periodic homogenisation of the same window");
  s.boolean("pipeline.multiscale", true,
            "Multiscale loop: an FE homogeneous beam with the RVE's effective properties against "
            "the MCA specimen's initial bending stiffness (needs pipeline.rve)");
  s.boolean(
      "pipeline.rve_plasticity", true,
      "RVE runs (MCA and FE) elastic-plastic even when effects.plasticity = false: their "
      "hardening slopes are what the RVE comparison is for (false: follow effects.plasticity)");
  s.real("pipeline.rve_automaton_size_um", 0.0, 0.0, 100.0, "um",
         "Automaton size of the MCA RVE run (absent: mca.automaton_size_um)");
  s.optional();
  s.choice("pipeline.multiscale_height", "mca_effective", {"mca_effective", "nominal"},
           "Height of the FE homogeneous beam: the MCA specimen's effective height "
           "((n - 1/3) rows of (sqrt 3/2) d, cermet-mca's convention) or specimen.height_um");
  s.real_list("pipeline.stiffness_window_deg", "0.2, 2.0", 0.0, 90.0, "deg",
              "Bending-angle window of the initial-stiffness fits (MCA elastic run and FE beam)");
  s.path("pipeline.sweep", "",
         "A cermet-study sweep folder (sweep.csv, fig6a/b PNGs) whose Fig. 6 plots the report "
         "shows",
         true);

  s.real("compare.smoothing_length_d", 2.0, 0.0, 100.0, "d",
         "Gaussian smoothing length (standard deviation) of both sigma_int fields, in automaton "
         "sizes",
         true);
  s.real_list("compare.sensitivity_lengths_d", "1, 4", 0.0, 100.0, "d",
              "Further smoothing lengths whose metrics are reported (not checked)");
  s.real("compare.grid_spacing_um", 0.5, 0.0, 100.0, "um", "Spacing of the comparison grid", true);
  s.real("compare.load_point_clearance_h", 1.0, 0.0, 100.0, "h",
         "Compared points lie at least this many specimen heights from every support and "
         "mandrel surface (Saint-Venant: contact stresses decay over ~h)");
  s.real("compare.max_relative_l2", 0.15, 0.0, 10.0, "",
         "Tolerance: relative L2 difference of the smoothed sigma_int maps, MCA vs FE");
  s.real("compare.min_correlation", 0.9, -1.0, 1.0, "",
         "Tolerance: Pearson correlation of the smoothed sigma_int maps");
  s.real("compare.min_gradient_ratio", 1.5, 0.0, 100.0, "",
         "Tolerance: interface gradient narrow / wide, in MCA and FE alike");
  s.real("compare.max_modulus_difference", 0.05, 0.0, 10.0, "",
         "Tolerance: RVE effective Young's modulus, |MCA / FE - 1|");
  s.real("compare.max_stiffness_difference", 0.05, 0.0, 10.0, "",
         "Tolerance: initial bending stiffness, |FE homogeneous beam / MCA - 1|");
  s.real("compare.plastic_threshold", 2e-4, 0.0, 1.0, "",
         "Smoothed equivalent plastic strain above which a grid point counts as plastic (a "
         "tenth of the binder's yield strain)");
  s.real("compare.min_plastic_iou", 0.5, 0.0, 1.0, "",
         "Tolerance: intersection over union of the two solvers' plastic zones (compared region)");
  s.real("compare.max_load_difference", 0.10, 0.0, 10.0, "",
         "Tolerance: mandrel force at the comparison angle, |MCA / FE - 1|");
  s.real("compare.max_hardening_slope_difference", 0.25, 0.0, 10.0, "",
         "Tolerance: RVE hardening slope, |MCA / FE - 1|");
}

namespace {

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string tok; std::getline(ss, tok, ',');) {
    const auto b = tok.find_first_not_of(" \t");
    const auto e = tok.find_last_not_of(" \t");
    if (b != std::string::npos) out.push_back(tok.substr(b, e - b + 1));
  }
  return out;
}

}  // namespace

Config read_config(const io::Parameters& p) {
  Config c;
  std::vector<std::string> listed = split_names(p.text("pipeline.stages"));
  const auto& order = stage_order();
  std::string accepted;
  for (const auto& s : order) accepted += (accepted.empty() ? "" : ", ") + s;
  for (const auto& s : listed)
    if (std::find(order.begin(), order.end(), s) == order.end())
      p.fail("pipeline.stages", "unknown stage '" + s + "'", accepted);
  if (listed.empty()) p.fail("pipeline.stages", "no stage listed", accepted);
  for (const auto& s : order)
    if (std::find(listed.begin(), listed.end(), s) != listed.end()) c.stages.push_back(s);

  c.interfaces = split_names(p.text("pipeline.interfaces"));
  if (c.interfaces.empty()) p.fail("pipeline.interfaces", "no interface kind", "narrow, wide");
  for (const auto& k : c.interfaces)
    if (k != "narrow" && k != "wide")
      p.fail("pipeline.interfaces", "unknown interface kind '" + k + "'", "narrow, wide");
  if (c.interfaces.size() > 2 || (c.interfaces.size() == 2 && c.interfaces[0] == c.interfaces[1]))
    p.fail("pipeline.interfaces", "an interface kind is listed twice", "narrow, wide");

  c.rve = p.boolean("pipeline.rve");
  c.multiscale = p.boolean("pipeline.multiscale");
  if (c.multiscale && !c.rve)
    p.fail("pipeline.multiscale", "the multiscale loop takes the RVE's effective properties",
           "pipeline.rve = true, or pipeline.multiscale = false");
  if (c.rve) {
    if (!p.has("rve.window_um"))
      p.fail("rve.window_um", "the RVE comparison needs a window", "x0, y0, width, height in um");
    const auto w = p.real_list("rve.window_um");
    if (w.size() != 4 || !(w[2] > 0 && w[3] > 0) || w[0] < 0 || w[1] < 0 ||
        w[0] + w[2] > p.real("specimen.width_um") + 1e-9 ||
        w[1] + w[3] > p.real("specimen.height_um") + 1e-9)
      p.fail("rve.window_um", "not a window inside the specimen",
             "x0, y0, width > 0, height > 0 with the window inside the specimen");
    std::copy(w.begin(), w.end(), c.rve_window_um.begin());
  }
  c.rve_plasticity = p.boolean("pipeline.rve_plasticity");
  if (p.has("pipeline.rve_automaton_size_um"))
    c.rve_automaton_size_um = p.real("pipeline.rve_automaton_size_um");
  const auto window = p.real_list("pipeline.stiffness_window_deg");
  if (window.size() != 2 || !(window[0] < window[1]))
    p.fail("pipeline.stiffness_window_deg", "not a window", "two angles, low < high");
  c.stiffness_window_deg = {window[0], window[1]};
  c.multiscale_mca_height = p.text("pipeline.multiscale_height") == "mca_effective";
  if (p.has("pipeline.sweep")) c.sweep = p.path("pipeline.sweep");

  // The MCA must reach the comparison angle: its state there is what the FE is compared with.
  if (p.real("bending.max_angle_deg") < p.real("bending.comparison_angle_deg"))
    p.fail("bending.max_angle_deg",
           "below bending.comparison_angle_deg: the MCA run would stop "
           "before the state the FE is compared with",
           ">= bending.comparison_angle_deg");

  const scene::Specimen specimen = scene::read_specimen(p);
  const scene::BendingFixture fixture = scene::read_bending(p, specimen);
  auto& b = c.bending;
  b.width_m = specimen.width_m;
  b.height_m = specimen.height_m;
  const double xc = 0.5 * specimen.width_m;
  b.cylinders = {
      {"left support", xc - 0.5 * fixture.span_m, -fixture.support_radius_m,
       fixture.support_radius_m},
      {"right support", xc + 0.5 * fixture.span_m, -fixture.support_radius_m,
       fixture.support_radius_m},
      {"mandrel", xc, specimen.height_m + fixture.mandrel_radius_m, fixture.mandrel_radius_m}};
  b.automaton_size_m = p.real("mca.automaton_size_um") * 1e-6;
  b.smoothing_length_m = p.real("compare.smoothing_length_d") * b.automaton_size_m;
  b.sensitivity_lengths_m.clear();
  for (double l : p.real_list("compare.sensitivity_lengths_d"))
    b.sensitivity_lengths_m.push_back(l * b.automaton_size_m);
  b.grid_spacing_m = p.real("compare.grid_spacing_um") * 1e-6;
  b.clearance_m = p.real("compare.load_point_clearance_h") * specimen.height_m;
  // The interface-gradient operator's keys and region, as both solvers read them.
  b.gradient_metric = scene::read_interface_metric(p);
  b.gradient_region = scene::bending_metric_region(specimen, fixture, b.gradient_metric);

  c.tolerances.max_relative_l2 = p.real("compare.max_relative_l2");
  c.tolerances.min_correlation = p.real("compare.min_correlation");
  c.tolerances.min_gradient_ratio = p.real("compare.min_gradient_ratio");
  c.tolerances.max_modulus_difference = p.real("compare.max_modulus_difference");
  c.tolerances.max_stiffness_difference = p.real("compare.max_stiffness_difference");
  c.tolerances.min_plastic_iou = p.real("compare.min_plastic_iou");
  c.tolerances.max_load_difference = p.real("compare.max_load_difference");
  c.tolerances.max_hardening_slope_difference = p.real("compare.max_hardening_slope_difference");
  b.plastic_threshold = p.real("compare.plastic_threshold");
  b.comparison_angle_deg = fixture.comparison_angle_deg;
  return c;
}

}  // namespace cermet::pipeline
