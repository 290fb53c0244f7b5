// Dynamic three-point bending (physics.md §9, paper section 3): two rigid support cylinders under
// the specimen, a rigid mandrel cylinder on top at mid-span moving down at V_load.
//   deflection f = mandrel travel after first contact;  bending angle α = 2·arctan(2f/L);
//   flexural stress σ_f = 3FL/(2bh²), F the mandrel force per unit thickness; normalised by σ_t
//   of the binder (paper Fig. 6);
//   strength = peak normalised stress; critical angle = α at the start of main-crack propagation,
//   by the rule "the load has fallen bending.critical_load_drop below its peak" (default 10 %);
//   fracture energy = area under normalised stress vs α (degrees) from 0 to failure, failure being
//   the load falling to bending.stop_load_fraction of its peak (or the angle limit).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fstream>
#include <optional>

#include "cermet/mca/interface_metrics.hpp"
#include "cermet/mca/pictures.hpp"
#include "cermet/mca/scenario.hpp"
#include "cermet/mca/scenarios.hpp"
#include "cermet/mixture/material_law.hpp"
#include "cermet/mixture/pair_strength.hpp"

namespace cermet::mca {

namespace {

constexpr double kDeg = M_PI / 180.0;

class BendingScenario : public Scenario {
 public:
  BendingScenario(const io::Parameters& p, const scene::Specimen& specimen)
      : specimen_(specimen),
        fixture_(scene::read_bending(p, specimen)),
        critical_drop_(p.real("bending.critical_load_drop")),
        stop_fraction_(p.real("bending.stop_load_fraction")),
        max_angle_rad_(p.real("bending.max_angle_deg") * kDeg),
        snapshot_angles_deg_(p.real_list("bending.snapshot_angles_deg")) {
    quasi_static_start_ = p.text("bending.start") == "quasi_static";
    smoothing_rad_ = p.real("bending.smoothing_deg") * kDeg;
    metric_ = scene::read_interface_metric(p);
    interface_kind_ = p.text("interface.kind");
    strength_ratio_ = p.real("interface.strength_ratio");
    normalising_stress_Pa_ = mixture::read_material_law(p).binder.tensile_strength_Pa();
    snapshot_angles_deg_.push_back(fixture_.comparison_angle_deg);
    std::sort(snapshot_angles_deg_.begin(), snapshot_angles_deg_.end());
    snapshot_angles_deg_.erase(
        std::unique(snapshot_angles_deg_.begin(), snapshot_angles_deg_.end()),
        snapshot_angles_deg_.end());
  }

  std::string name() const override { return "three-point bending"; }

  void setup(Model& model, SolverSettings& settings) override {
    const auto& a = model.automata;
    double ymin = 1e300, ymax = -1e300, xmin = 1e300, xmax = -1e300;  // reference extent
    for (std::size_t i = 0; i < a.size(); ++i) {
      ymin = std::min(ymin, a.ref_y[i]);
      ymax = std::max(ymax, a.ref_y[i]);
      xmin = std::min(xmin, a.ref_x[i]);
      xmax = std::max(xmax, a.ref_x[i]);
    }
    const double half = 0.5 * model.geometry().size_m;
    const double xc = 0.5 * (xmin + xmax);
    // Cylinders start touching the nearest automaton exactly (no gap: a gap would let the
    // specimen move freely first and then be struck; no overlap: no initial force).
    const auto touching_height = [&](double cx, double radius, bool above) {
      const double reach = radius + half;
      double y = above ? -1e300 : 1e300;
      for (std::size_t i = 0; i < a.size(); ++i) {
        const double dx = a.ref_x[i] - cx;
        if (std::abs(dx) >= reach) continue;
        const double dy = std::sqrt(reach * reach - dx * dx);
        y = above ? std::max(y, a.ref_y[i] + dy) : std::min(y, a.ref_y[i] - dy);
      }
      return y;
    };
    for (int side : {-1, 1}) {
      RigidCylinder support;
      support.name = side < 0 ? "support_left" : "support_right";
      support.centre_x_m = xc + side * 0.5 * fixture_.span_m;
      support.centre_y_m = touching_height(support.centre_x_m, fixture_.support_radius_m, false);
      support.radius_m = fixture_.support_radius_m;
      model.cylinders.push_back(support);
    }
    RigidCylinder mandrel;
    mandrel.name = "mandrel";
    mandrel.centre_x_m = xc;
    mandrel.centre_y_m = touching_height(xc, fixture_.mandrel_radius_m, true);
    mandrel.radius_m = fixture_.mandrel_radius_m;
    mandrel.velocity_y_m_per_s = -fixture_.velocity_m_per_s;
    model.cylinders.push_back(mandrel);
    mandrel_index_ = model.cylinders.size() - 1;
    settings.load_ramp_time_s = fixture_.ramp_time_s;
    if (quasi_static_start_) start_with_beam_velocity_field(model, xc, 0.5 * (ymin + ymax));
    if (fixture_.friction_coefficient > 0) {
      settings.effects.friction = true;
      settings.friction_coefficient = fixture_.friction_coefficient;
    }
  }

  double expected_duration_s(const Solver&) const override {
    // Until the angle limit (the run usually stops earlier, at failure).
    return fixture_.deflection_m(max_angle_rad_) / fixture_.velocity_m_per_s +
           0.5 * fixture_.ramp_time_s;
  }

  std::vector<std::string> columns() const override {
    return {"deflection_um", "bending_angle_deg", "force_N_per_m", "normalized_stress",
            "mandrel_contacts"};
  }

  std::vector<double> observe(const Solver& s) override {
    const RigidCylinder& m = s.model().cylinders[mandrel_index_];
    force_ = m.force_y_N_per_m;  // the specimen pushes the mandrel up (+y)
    if (contact_travel_ < 0 && m.contacts > 0) contact_travel_ = m.travel_m;
    const double f = contact_travel_ < 0 ? 0.0 : m.travel_m - contact_travel_;
    alpha_ = fixture_.bending_angle_rad(f);
    const double sn =
        fixture_.flexural_stress_Pa(force_, specimen_.height_m) / normalising_stress_Pa_;
    // Fracture energy: trapezoid of σ_f/σ_t over α in degrees, until failure.
    if (!failed_ && !curve_.empty())
      energy_ += 0.5 * (sn + curve_.back().second) * (alpha_ - curve_.back().first) / kDeg;
    curve_.emplace_back(alpha_, sn);
    if (sn > raw_peak_) raw_peak_ = sn;
    // The rules act on the load averaged over a window of bending.smoothing_deg: the mandrel
    // touches a few automata at a time and the specimen rings, so the raw load jitters by a few
    // per cent — more than enough to fake a 10 % drop at d = 1 μm.
    double sum = 0;
    int count = 0;
    for (auto it = curve_.rbegin(); it != curve_.rend() && it->first >= alpha_ - smoothing_rad_;
         ++it)
      sum += it->second, ++count;
    smoothed_ = sum / count;
    const double smoothed_alpha = std::max(0.0, alpha_ - 0.5 * smoothing_rad_);
    if (smoothed_ > peak_) {
      peak_ = smoothed_;
      alpha_at_peak_ = smoothed_alpha;
    }
    smoothed_curve_.emplace_back(smoothed_alpha, smoothed_);
    const bool cracking = !s.breaks().empty();
    if (!failed_ && cracking && smoothed_ < stop_fraction_ * peak_) {
      failed_ = true;
      failure_alpha_ = smoothed_alpha;
      broken_at_failure_ = s.broken_by_type();
    }
    if (!comparison_captured_ && alpha_ >= fixture_.comparison_angle_deg * kDeg)
      capture_comparison(s);
    return {f * 1e6, alpha_ / kDeg, force_, sn, double(m.contacts)};
  }

  double progress(const Solver&) const override {
    return failed_ ? 1.0 : std::min(1.0, alpha_ / max_angle_rad_);
  }
  /// Done at failure — but not before the comparison angle, whose state the MCA–FE comparison and
  /// the interface metrics need (a weak specimen may fail earlier; the few extra degrees are
  /// cheap).
  bool finished(const Solver&) const override {
    return (failed_ && comparison_captured_) || alpha_ >= max_angle_rad_;
  }

  std::string status(const Solver& s) const override {
    char buf[200];
    const auto b = s.broken_by_type();
    std::snprintf(
        buf, sizeof buf,
        "alpha %.2f deg, sigma_f/sigma_t %.3f (peak %.3f), broken b/t/i/g %ld/%ld/%ld/%ld",
        alpha_ / kDeg, smoothed_, peak_, b[0], b[1], b[2], b[3]);
    return buf;
  }

  bool snapshot_due(const Solver&, std::string& label) override {
    if (next_snapshot_ < snapshot_angles_deg_.size() &&
        alpha_ >= snapshot_angles_deg_[next_snapshot_] * kDeg) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "alpha_%.2f_deg", snapshot_angles_deg_[next_snapshot_]);
      label = buf;
      ++next_snapshot_;
      return true;
    }
    return false;
  }

  /// Critical angle: after the global peak of the smoothed load, the first angle at which it
  /// has fallen critical_drop below that peak — the start of main-crack propagation. (A drop
  /// before the global peak, e.g. early debonding from which the load recovers, does not count.)
  double critical_angle_rad() const {
    bool after_peak = false;
    for (const auto& [a, v] : smoothed_curve_) {
      if (a >= alpha_at_peak_ && v >= peak_) after_peak = true;
      if (after_peak && v < (1.0 - critical_drop_) * peak_) return a;
    }
    return -1.0;
  }

  /// Pictures of the moment (paper Figs. 7 and 8): the crack pattern at every snapshot angle and
  /// at the end, the stress-intensity map of the central part at the comparison angle.
  void on_snapshot(const Solver& s, const std::string& label,
                   const io::StagedOutput& out) override {
    const Model& m = s.model();
    char caption[256];
    std::snprintf(caption, sizeof caption, "%s interface, σ_t^bound = %.2f σ_t^NiCr, α = %.2f°",
                  interface_kind_.c_str(), strength_ratio_, alpha_ / kDeg);
    PictureOptions opt;
    opt.caption = caption;
    write_crack_pattern_png(m, out.file("crack_" + label + ".png"), opt);
    if (comparison_captured_ && !stress_map_written_) {
      stress_map_written_ = true;
      const auto& mandrel = m.cylinders[mandrel_index_];
      double ymin = 1e300, ymax = -1e300;
      for (std::size_t i = 0; i < m.automata.size(); ++i) {
        ymin = std::min(ymin, m.automata.ref_y[i] + m.automata.uy[i]);
        ymax = std::max(ymax, m.automata.ref_y[i] + m.automata.uy[i]);
      }
      const double rim = m.geometry().size_m / std::sqrt(3.0);  // hexagon's vertex radius
      opt.window_m =
          std::array<double, 4>{mandrel.centre_x_m - metric_.half_width_m,
                                mandrel.centre_x_m + metric_.half_width_m, ymin - rim, ymax + rim};
      write_stress_intensity_png(m, out.file("stress_intensity_" + label + ".png"), opt);
    }
  }

  nlohmann::json results(const Solver& s) const override {
    const double critical_alpha_ = critical_angle_rad();
    const auto broken = failed_ ? broken_at_failure_ : s.broken_by_type();
    const long total = broken[0] + broken[1] + broken[2] + broken[3];
    nlohmann::json by_type;
    for (int t = 0; t < mixture::kPairTypeCount; ++t)
      by_type[mixture::to_string(mixture::PairType(t))] = broken[std::size_t(t)];
    const double interface_share = total ? double(broken[2]) / double(total) : 0.0;
    const auto slopes = loading_slopes();
    return {
        {"strength_normalized", peak_},
        {"strength_rule", "peak of the load averaged over bending.smoothing_deg"},
        {"raw_peak_normalized", raw_peak_},
        {"strength_MPa", peak_ * normalising_stress_Pa_ / 1e6},
        {"normalizing_stress_MPa", normalising_stress_Pa_ / 1e6},
        {"angle_at_peak_deg", alpha_at_peak_ / kDeg},
        {"critical_angle_deg",
         critical_alpha_ >= 0 ? nlohmann::json(critical_alpha_ / kDeg) : nlohmann::json(nullptr)},
        {"critical_angle_rule",
         "first bending angle after the peak at which the mandrel load (averaged over "
         "bending.smoothing_deg) has fallen " +
             std::to_string(int(std::lround(critical_drop_ * 100))) + " % below its peak"},
        {"fracture_energy_normalized_deg", energy_},
        {"fracture_energy_rule",
         "area under sigma_f/sigma_t^binder vs bending angle (deg) from 0 until the load fell to " +
             std::to_string(int(std::lround(stop_fraction_ * 100))) +
             " % of its peak with bonds broken (or the angle limit)"},
        {"failed", failed_},
        {"failure_angle_deg",
         failed_ ? nlohmann::json(failure_alpha_ / kDeg) : nlohmann::json(nullptr)},
        {"final_angle_deg", alpha_ / kDeg},
        {"broken_bonds_at_failure", by_type},
        {"broken_bonds_total", total},
        {"interface_share", interface_share},
        {"fracture_mode", total == 0               ? "none"
                          : interface_share >= 0.5 ? "interfacial"
                                                   : "matrix"},
        {"initial_slope_per_deg", slopes.first},
        {"hardening_slope_per_deg", slopes.second},
        {"fixture", scene::to_json(fixture_)},
        {"comparison_state", comparison_},
    };
  }

  void write_outputs(const Solver&, const io::StagedOutput& out) const override {
    if (comparison_rows_.empty()) return;
    std::ofstream f(out.file("stress_at_comparison_angle.csv"));
    f << "# state at bending angle " << comparison_["bending_angle_deg"].get<double>()
      << " deg (bending.comparison_angle_deg)\n"
      << "x_ref_um,y_ref_um,x_um,y_um,sigma_int_MPa,sxx_MPa,syy_MPa,sxy_MPa,phase,tic_fraction,"
         "particle_id\n"
      << comparison_rows_;
  }

 private:
  /// Slopes of the loading curve (normalised stress per degree of bending angle), by least
  /// squares on the raw curve up to the peak (or the end when there is none):
  ///  * initial: the elastic part, below 30 % of the peak load;
  ///  * hardening: the part after the knee — from where the load first falls 10 % below the
  ///    initial line, skipping the first quarter of what follows (the knee itself), to the peak.
  ///    Null when the specimen failed before its loading curve bent over (no hardening part).
  std::pair<nlohmann::json, nlohmann::json> loading_slopes() const {
    const double end = peak_ > 0 && failed_ ? alpha_at_peak_ : alpha_;
    const auto fit = [&](auto&& take) -> std::optional<std::pair<double, double>> {
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      int n = 0;
      for (const auto& [a, sn] : curve_) {
        if (a > end) break;
        if (!take(a, sn)) continue;
        const double x = a / kDeg;
        sx += x, sy += sn, sxx += x * x, sxy += x * sn, ++n;
      }
      if (n < 3) return std::nullopt;
      const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
      return std::pair{slope, (sy - slope * sx) / n};
    };
    const auto initial = fit([&](double, double sn) { return sn > 0 && sn < 0.3 * peak_; });
    if (!initial) return {nullptr, nullptr};
    const auto [s0, c0] = *initial;
    double knee = -1;
    for (const auto& [a, sn] : curve_) {
      if (a > end) break;
      if (sn > 0.3 * peak_ && sn < 0.9 * (s0 * a / kDeg + c0)) {
        knee = a;
        break;
      }
    }
    if (knee < 0) return {s0, nullptr};
    const double from = knee + 0.25 * (end - knee);
    const auto hardening = fit([&](double a, double) { return a >= from; });
    return {s0, hardening ? nlohmann::json(hardening->first) : nlohmann::json(nullptr)};
  }

  /// The state at the comparison angle (paper Fig. 8, α = 3.5°): the interface-gradient operator
  /// in the central part of the specimen, away from the load points
  /// (docs/theory/interface-gradient.md), and every automaton's stress for the MCA–FE comparison.
  void capture_comparison(const Solver& s) {
    comparison_captured_ = true;
    const Model& m = s.model();
    const mixture::GradientRegion region =
        scene::bending_metric_region(specimen_, fixture_, metric_);
    // Broken bonds at the capture: the gradients mean the pre-fracture state only when none are
    // (a run with fracture on may have cracked before 3.5°; the study tables carry this count).
    const auto broken = s.broken_by_type();
    comparison_ = {{"bending_angle_deg", alpha_ / kDeg},
                   {"time_us", s.time_s() * 1e6},
                   {"broken_bonds", broken[0] + broken[1] + broken[2] + broken[3]},
                   {"interface_gradient", interface_gradient_metrics(m, metric_, region)},
                   {"output", "stress_at_comparison_angle.csv"}};
    const auto& a = m.automata;
    const auto sigma = automaton_stress_intensity_Pa(m);
    comparison_rows_.clear();
    char buf[256];
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.5f,%.5f,%.5f,%.5f,%.6g,%.6g,%.6g,%.6g,%d,%.4f,%d\n",
                    a.ref_x[i] * 1e6, a.ref_y[i] * 1e6, (a.ref_x[i] + a.ux[i]) * 1e6,
                    (a.ref_y[i] + a.uy[i]) * 1e6, sigma[i] * 1e-6, a.sxx[i] * 1e-6, a.syy[i] * 1e-6,
                    a.sxy[i] * 1e-6, int(a.phase[i]), double(a.tic_fraction[i]), a.particle[i]);
      comparison_rows_ += buf;
    }
  }

  /// The specimen starts moving as the quasi-static solution would at constant mandrel speed:
  /// the Euler–Bernoulli shape of a simply supported beam under a central load,
  ///   ŵ(u) = 3u − 4u³, u = (L/2 − |x − x_c|)/L (1 at mid-span, 0 at the supports, linear beyond),
  /// v_y = −V·ŵ, cross-sections rotating with the slope: ω = dv_y/dx, v_x = −(y − y_0)·ω.
  /// Starting from rest instead, the free specimen is struck by the mandrel and rings at its
  /// flexural period (~0.2 μs here), which at V = 0.4–4 m/s spans the first degree of bending
  /// and drowns the load curve in inertia forces.
  void start_with_beam_velocity_field(Model& model, double xc, double y0) const {
    auto& a = model.automata;
    const double L = fixture_.span_m, V = fixture_.velocity_m_per_s;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double xr = a.ref_x[i] - xc;
      const double u = (0.5 * L - std::abs(xr)) / L;
      double w = 0, dw = 0;  // shape and its x-derivative
      if (u >= 0) {
        w = 3 * u - 4 * u * u * u;
        dw = -(3 - 12 * u * u) / L * (xr > 0 ? 1.0 : -1.0);
      } else {
        w = 3 * u;
        dw = -3.0 / L * (xr > 0 ? 1.0 : -1.0);
      }
      const double vy = -V * w, slope_rate = -V * dw;
      a.vy[i] = vy;
      a.vx[i] = -(a.ref_y[i] - y0) * slope_rate;
      a.omega[i] = slope_rate;
    }
  }

  bool quasi_static_start_ = true;
  bool comparison_captured_ = false, stress_map_written_ = false;
  std::string interface_kind_;
  double strength_ratio_ = 1.0;
  nlohmann::json comparison_ = nullptr;
  std::string comparison_rows_;
  scene::InterfaceMetricSettings metric_;
  scene::Specimen specimen_;
  scene::BendingFixture fixture_;
  double critical_drop_, stop_fraction_, max_angle_rad_;
  std::vector<double> snapshot_angles_deg_;
  std::size_t next_snapshot_ = 0;
  double normalising_stress_Pa_ = 1;
  std::size_t mandrel_index_ = 0;
  double contact_travel_ = -1;
  double force_ = 0, alpha_ = 0, peak_ = 0, alpha_at_peak_ = 0;
  double failure_alpha_ = -1, energy_ = 0;
  std::vector<std::pair<double, double>> smoothed_curve_;
  double smoothing_rad_ = 0.25 * kDeg, smoothed_ = 0, raw_peak_ = 0;
  bool failed_ = false;
  std::array<long, 4> broken_at_failure_{0, 0, 0, 0};
  std::vector<std::pair<double, double>> curve_;
};

}  // namespace

void declare_bending_scenario_parameters(io::ParameterSchema& s) {
  scene::declare_bending_parameters(s);
  s.real("bending.critical_load_drop", 0.10, 0.0, 1.0, "",
         "Critical angle: the load has fallen this fraction below its peak", true, true);
  s.real("bending.stop_load_fraction", 0.3, 0.0, 1.0, "",
         "Failure (end of run and of the fracture-energy integral): with bonds broken, the load "
         "has fallen to this fraction of its peak",
         true, true);
  s.choice(
      "bending.start", "quasi_static", {"quasi_static", "rest"},
      "Initial motion: the quasi-static beam velocity field at V (no start-up ringing), or rest");
  s.real("bending.smoothing_deg", 0.25, 0.0, 10.0, "deg",
         "Window of the load average the strength, critical-angle and failure rules act on");
  scene::declare_interface_metric_parameters(s);
  s.real("bending.max_angle_deg", 20.0, 0.0, 90.0, "deg", "Stop at this bending angle", true);
  s.real_list("bending.snapshot_angles_deg", "1, 2, 3.5, 5, 7, 9", 0.0, 90.0, "deg",
              "Bending angles of the crack-pattern snapshots (Fig. 7)");
}

std::unique_ptr<Scenario> make_bending_scenario(const io::Parameters& p, const scene::Specimen& s) {
  return std::make_unique<BendingScenario>(p, s);
}

void declare_scenario_parameters(io::ParameterSchema& s) {
  s.choice("scene.kind", "bending", {"bending", "uniaxial", "patch"},
           "The test: three-point bending, uniaxial tension/compression, or the patch test");
  declare_uniaxial_parameters(s);
  declare_bending_scenario_parameters(s);
}

std::unique_ptr<Scenario> make_scenario(const io::Parameters& p, const scene::Specimen& s) {
  const std::string kind = p.text("scene.kind");
  if (kind == "uniaxial") return make_uniaxial_scenario(p);
  if (kind == "patch") return make_patch_scenario(p);
  return make_bending_scenario(p, s);
}

}  // namespace cermet::mca
