// Dynamic three-point bending (docs/theory/bending-test.md, paper section 3): two rigid support
// cylinders under the specimen, a rigid mandrel cylinder on top at mid-span moving down at V_load.
//   deflection f = mandrel travel after first contact;  bending angle α = 2·arctan(2f/L);
//   flexural stress σ_f = 3FL/(2bh²), F the mandrel force per unit thickness; normalised by σ_t
//   of the binder (paper Fig. 6);
//   strength = peak normalised stress; critical angle = α at the start of fracture-driven load
//   loss, by the rule "with bonds broken, the load has fallen bending.critical_load_drop below its
//   peak" (default 10 %; none without broken bonds);
//   fracture energy = area under normalised stress vs α (degrees) from 0 to failure, failure being
//   the load falling to bending.stop_load_fraction of its peak (or the angle limit).
// The cylinders push the specimen through load patches (docs/theory/load-points.md §2); beside
// the mandrel travel the run reports the beam's own deflection, the plastic work near the load
// points and in the span, breaks by cause, and the load curve's straightness (§3–§6).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fstream>
#include <optional>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"
#include "cermet/mca/bending_gauges.hpp"
#include "cermet/mca/interface_metrics.hpp"
#include "cermet/mca/load_program.hpp"
#include "cermet/mca/pictures.hpp"
#include "cermet/mca/scenario.hpp"
#include "cermet/mca/scenarios.hpp"
#include "cermet/mca/state_stream.hpp"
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
    const std::string contact = p.text("bending.load_contact");
    law_ = contact == "patch" ? CylinderContactLaw::LoadPatch
           : contact == "pad" ? CylinderContactLaw::WinklerPad
                              : CylinderContactLaw::AutomatonPenalty;
    pad_stiffness_Pa_per_m_ = p.real("bending.pad_stiffness_GPa_per_um") * 1e15;
    patch_half_width_m_ = p.real("bending.patch_half_width_um") * 1e-6;
    patch_stiffness_Pa_ = p.real("bending.patch_stiffness_GPa") * 1e9;
    if (law_ == CylinderContactLaw::LoadPatch && fixture_.friction_coefficient > 0)
      p.fail("bending.friction", "the load patch is frictionless",
             "0 with bending.load_contact = patch");
    load_point_distance_m_ = p.real("bending.load_point_distance_um") * 1e-6;
    // The kinetic guard (docs/theory/mass-scaling.md §4) watches the runs with mass scaling on.
    kinetic_guard_ = p.text("mca.mass_scaling") != "off";
    max_kinetic_ratio_ = p.real("mca.mass_scaling_max_kinetic_ratio");
    snapshot_angles_deg_.push_back(fixture_.comparison_angle_deg);
    std::sort(snapshot_angles_deg_.begin(), snapshot_angles_deg_.end());
    if (p.has("bending.program")) {
      program_text_ = p.text("bending.program");
      try {
        steps_ = parse_load_program(program_text_, kProgramLimits);
      } catch (const std::invalid_argument& e) {
        p.fail("bending.program", e.what(), load_program_form(kProgramLimits, "deg"));
      }
      program_origin_ = p.origin("bending.program");
    }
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
    // A load patch's flat shoe starts touching the highest (lowest) automaton under it: the
    // mean penetration starts at zero (load-points.md §2).
    const bool patch = law_ == CylinderContactLaw::LoadPatch;
    const auto touching_height = [&](double cx, double radius, bool above) {
      const double reach = radius + half;
      double y = above ? -1e300 : 1e300;
      for (std::size_t i = 0; i < a.size(); ++i) {
        const double dx = a.ref_x[i] - cx;
        if (std::abs(dx) >= (patch ? patch_half_width_m_ : reach)) continue;
        const double dy = patch ? reach : std::sqrt(reach * reach - dx * dx);
        y = above ? std::max(y, a.ref_y[i] + dy) : std::min(y, a.ref_y[i] - dy);
      }
      return y;
    };
    // Patches and pads touch the specimen's surface facing them (load-points.md §2, §4); a pad's
    // automaton carries a face of one column spacing d.
    const auto attach_law = [&](RigidCylinder& c, bool top) {
      c.law = law_;
      if (law_ == CylinderContactLaw::AutomatonPenalty) return;
      c.pad_stiffness_Pa_per_m = pad_stiffness_Pa_per_m_;
      c.face_length_m = model.geometry().size_m;
      c.patch_half_width_m = patch_half_width_m_;
      c.patch_stiffness_Pa = patch_stiffness_Pa_;
      c.inward_x = 0.0;
      c.inward_y = top ? -1.0 : 1.0;
      c.surface = exposed_surface(model, top);
    };
    for (int side : {-1, 1}) {
      RigidCylinder support;
      support.name = side < 0 ? "support_left" : "support_right";
      support.centre_x_m = xc + side * 0.5 * fixture_.span_m;
      support.centre_y_m = touching_height(support.centre_x_m, fixture_.support_radius_m, false);
      support.radius_m = fixture_.support_radius_m;
      attach_law(support, false);
      model.cylinders.push_back(support);
    }
    RigidCylinder mandrel;
    mandrel.name = "mandrel";
    mandrel.centre_x_m = xc;
    mandrel.centre_y_m = touching_height(xc, fixture_.mandrel_radius_m, true);
    mandrel.radius_m = fixture_.mandrel_radius_m;
    mandrel.velocity_y_m_per_s = -fixture_.velocity_m_per_s;
    attach_law(mandrel, true);
    model.cylinders.push_back(mandrel);
    mandrel_index_ = model.cylinders.size() - 1;
    beam_gauge_ = BeamDeflectionGauge(model, xc, fixture_.span_m);
    plastic_gauge_ = PlasticWorkGauge(mandrel_index_, 0.5 * (ymin + ymax), load_point_distance_m_);
    settings.load_ramp_time_s = fixture_.ramp_time_s;
    if (!steps_.empty()) {
      // Waypoints are bending angles; the program drives the mandrel travel, which starts at
      // first contact (the mandrel is placed touching): f = (L/2)·tan(α/2). With the
      // quasi-static start the specimen moves at V from t = 0, and so does the mandrel.
      std::vector<VelocityProgram::Step> travel = steps_;
      for (auto& st : travel)
        if (st.kind == VelocityProgram::Step::Kind::Move)
          st.value = fixture_.deflection_m(st.value * kDeg);
      try {
        program_ = std::make_shared<VelocityProgram>(VelocityProgram::from_steps(
            travel, fixture_.velocity_m_per_s, fixture_.ramp_time_s, quasi_static_start_));
      } catch (const std::invalid_argument& e) {
        throw io::InputError(io::input_message(
            program_origin_, "bending.program", e.what(),
            load_program_sequence_form(kProgramLimits, "deg", "bending.ramp_time_us")));
      }
      settings.velocity_program = program_;
    }
    if (quasi_static_start_) start_with_beam_velocity_field(model, xc, 0.5 * (ymin + ymax));
    if (fixture_.friction_coefficient > 0) {
      settings.effects.friction = true;
      settings.friction_coefficient = fixture_.friction_coefficient;
    }
  }

  double expected_duration_s(const Solver&) const override {
    if (program_) return program_->end_time_s();
    // Until the angle limit (the run usually stops earlier, at failure).
    return fixture_.deflection_m(max_angle_rad_) / fixture_.velocity_m_per_s +
           0.5 * fixture_.ramp_time_s;
  }

  std::vector<std::string> columns() const override {
    return {"deflection_um",
            "bending_angle_deg",
            "force_N_per_m",
            "normalized_stress",
            "mandrel_contacts",
            "beam_deflection_um",
            "beam_bending_angle_deg",
            "plastic_near_mandrel_J_per_m",
            "plastic_near_supports_J_per_m",
            "plastic_span_J_per_m"};
  }

  std::vector<double> observe(const Solver& s) override {
    const RigidCylinder& m = s.model().cylinders[mandrel_index_];
    force_ = m.force_y_N_per_m;  // the specimen pushes the mandrel up (+y)
    if (contact_travel_ < 0 && m.contacts > 0) contact_travel_ = m.travel_m;
    const double f = contact_travel_ < 0 ? 0.0 : m.travel_m - contact_travel_;
    alpha_ = fixture_.bending_angle_rad(f);
    const double w = beam_gauge_.deflection_m(s.model());
    const double alpha_beam = fixture_.bending_angle_rad(w);
    const PlasticWorkSplit plastic = plastic_gauge_.measure(s.model());
    tally_.update(s.model(), s.breaks());
    const double sn =
        fixture_.flexural_stress_Pa(force_, specimen_.height_m) / normalising_stress_Pa_;
    // With a load program the rules (strength, critical angle, failure, fracture energy, slopes)
    // act on virgin loading only: the angle as large as it has ever been. Unloading and
    // reloading below it are in series.csv, not in the rules' curves (load-programs.md §3).
    const bool virgin = !program_ || alpha_ >= max_alpha_;
    max_alpha_ = std::max(max_alpha_, alpha_);
    if (!virgin) {
      plastic_now_ = plastic;
      return row(f, alpha_beam, w, m.contacts, sn, plastic);
    }
    // Fracture energy: trapezoid of σ_f/σ_t over α in degrees, until failure.
    if (!failed_ && !curve_.empty())
      energy_ += 0.5 * (sn + curve_.back().second) * (alpha_ - curve_.back().first) / kDeg;
    curve_.emplace_back(alpha_, sn);
    samples_.push_back({alpha_, alpha_beam, f, w, force_, sn});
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
    {
      const EnergyLedger& e = s.energy();
      kinetic_samples_.push_back(
          {alpha_, smoothed_, e.external_work > 0 ? e.kinetic / e.external_work : -1.0});
    }
    if (smoothed_ > peak_) {
      peak_ = smoothed_;
      alpha_at_peak_ = smoothed_alpha;
      peak_sample_ = kinetic_samples_.size() - 1;
      // The sample at which the smoothed peak is reached (load-points.md §5).
      const EnergyLedger& e = s.energy();
      at_peak_ = {{"bending_angle_deg", alpha_ / kDeg},
                  {"beam_bending_angle_deg", alpha_beam / kDeg},
                  {"kinetic_J_per_m", e.kinetic},
                  {"external_work_J_per_m", e.external_work},
                  {"kinetic_to_external_work", e.external_work > 0
                                                   ? nlohmann::json(e.kinetic / e.external_work)
                                                   : nlohmann::json(nullptr)},
                  {"plastic_work", plastic.to_json()}};
    }
    const long broken_now = tally_.total();
    smoothed_curve_.push_back({smoothed_alpha, smoothed_, broken_now});
    if (!failed_ && broken_now > 0 && smoothed_ < stop_fraction_ * peak_) {
      failed_ = true;
      failure_alpha_ = smoothed_alpha;
      tally_at_failure_ = tally_;
      plastic_at_failure_ = plastic;
    }
    plastic_now_ = plastic;
    if (!comparison_captured_ && alpha_ >= fixture_.comparison_angle_deg * kDeg)
      capture_comparison(s);
    return row(f, alpha_beam, w, m.contacts, sn, plastic);
  }

  double progress(const Solver& s) const override {
    if (failed_) return 1.0;
    if (program_) return std::min(1.0, s.time_s() / program_->end_time_s());
    return std::min(1.0, alpha_ / max_angle_rad_);
  }
  /// Done at failure — but not before the comparison angle, whose state the MCA–FE comparison and
  /// the interface metrics need (a weak specimen may fail earlier; the few extra degrees are
  /// cheap). A load program ends the run when it ends.
  bool finished(const Solver& s) const override {
    return (failed_ && comparison_captured_) || alpha_ >= max_angle_rad_ ||
           (program_ && s.time_s() >= program_->end_time_s());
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
      scheduled_snapshot_deg_.emplace_back(label, snapshot_angles_deg_[next_snapshot_]);
      ++next_snapshot_;
      return true;
    }
    return false;
  }

  /// The bending angle is the time axis, as in the FE's fields. A scheduled snapshot is the first
  /// observation at or past its angle and is shown at that angle, so that ParaView pairs it with
  /// the FE step of the same angle; its exact angle (a few thousandths of a degree more) is the
  /// field `bending_angle_deg`.
  SnapshotClock snapshot_clock(const Solver& s, const std::string& label) const override {
    double shown_deg = alpha_ / kDeg;
    for (const auto& [name, angle_deg] : scheduled_snapshot_deg_)
      if (name == label) shown_deg = angle_deg;
    return {"bending_angle_deg",
            shown_deg,
            {{"bending_angle_deg", alpha_ / kDeg}, {"time_s", s.time_s()}}};
  }

  /// Critical angle: after the global peak of the smoothed load, the first angle at which it
  /// has fallen critical_drop below that peak with bonds broken — the start of fracture-driven
  /// load loss. (A drop before the global peak, e.g. early debonding from which the load
  /// recovers, does not count; nor does a drop without any broken bond, which is yielding or
  /// ringing.) Negative when there is none; `reason` says why.
  double critical_angle_rad(std::string& reason) const {
    bool after_peak = false;
    double unbroken_drop = -1;
    for (const auto& [a, v, broken] : smoothed_curve_) {
      if (a >= alpha_at_peak_ && v >= peak_) after_peak = true;
      if (!after_peak || !(v < (1.0 - critical_drop_) * peak_)) continue;
      if (broken > 0) {
        reason =
            "the load fell below the threshold with " + std::to_string(broken) + " bond(s) broken";
        return a;
      }
      if (unbroken_drop < 0) unbroken_drop = a;
    }
    char buf[256];
    if (tally_.total() == 0) {
      std::snprintf(
          buf, sizeof buf, "no bond broke by the end of the run (%.3g deg)%s", alpha_ / kDeg,
          unbroken_drop >= 0 ? "; the load fell below the threshold without fracture" : "");
    } else {
      std::snprintf(buf, sizeof buf,
                    "with bonds broken, the load did not fall below the threshold after its peak "
                    "by the end of the run (%.3g deg)",
                    alpha_ / kDeg);
    }
    reason = buf;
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

  nlohmann::json results(const Solver&) const override {
    std::string critical_note;
    const double critical_alpha = critical_angle_rad(critical_note);
    const BreakTally& tally = failed_ ? tally_at_failure_ : tally_;
    const long total = tally.total();
    nlohmann::json by_type;
    for (int t = 0; t < mixture::kPairTypeCount; ++t)
      by_type[mixture::to_string(mixture::PairType(t))] = tally.by_type(t);
    // Interfacial fracture is debonding: Drucker–Prager breaks of interface bonds. The interface
    // bonds a binder automaton loses when it reaches its ultimate strain are binder failure,
    // counted apart (load-points.md §6).
    const double interface_share = tally.interface_share();
    long ultimate_bonds = 0;
    for (int t = 0; t < mixture::kPairTypeCount; ++t)
      ultimate_bonds += tally.bonds(BreakCause::UltimateStrain, t);
    const auto slopes = loading_slopes();
    const auto number = [](const std::optional<double>& v) {
      return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
    };
    return {
        {"strength_normalized", peak_},
        {"strength_rule", "peak of the load averaged over bending.smoothing_deg"},
        {"raw_peak_normalized", raw_peak_},
        {"strength_MPa", peak_ * normalising_stress_Pa_ / 1e6},
        {"normalizing_stress_MPa", normalising_stress_Pa_ / 1e6},
        {"angle_at_peak_deg", alpha_at_peak_ / kDeg},
        {"critical_angle_deg",
         critical_alpha >= 0 ? nlohmann::json(critical_alpha / kDeg) : nlohmann::json(nullptr)},
        {"critical_angle_note", critical_note},
        {"critical_angle_rule",
         "first bending angle after the peak at which the mandrel load (averaged over "
         "bending.smoothing_deg) has fallen " +
             std::to_string(int(std::lround(critical_drop_ * 100))) +
             " % below its peak with at least one bond broken; none without broken bonds"},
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
        {"broken_bonds_by_cause", tally.to_json()},
        {"interface_share", interface_share},
        {"interface_share_rule",
         "Drucker-Prager breaks of interface bonds / all broken bonds (at failure)"},
        {"interface_share_all_causes", tally.interface_share_all_causes()},
        {"ultimate_strain_failures",
         {{"automata", tally.failed_automata()},
          {"automata_at_interface", tally.failed_at_interface()},
          {"bonds", ultimate_bonds},
          {"rule",
           "automata whose equivalent plastic strain reached the ultimate strain (all their bonds "
           "released); at_interface: those with a pair of interface or transition type"}}},
        {"fracture_mode", total == 0               ? "none"
                          : interface_share >= 0.5 ? "interfacial"
                                                   : "matrix"},
        {"initial_slope_per_deg", number(slopes.initial_by_travel)},
        {"initial_slope_by_beam_deflection_per_deg", number(slopes.initial_by_beam)},
        {"initial_stiffness_N_per_m_per_um",
         {{"by_mandrel_travel", number(slopes.stiffness_by_travel)},
          {"by_beam_deflection", number(slopes.stiffness_by_beam)},
          {"rule",
           "least squares of the mandrel force against the mandrel travel and against the beam "
           "deflection over the samples below 30 % of the peak load (the initial-slope rule)"}}},
        {"hardening_slope_per_deg", slopes.hardening},
        {"at_peak", at_peak_},
        {"kinetic_to_external_work_at_peak",
         at_peak_.is_object() ? at_peak_["kinetic_to_external_work"] : nlohmann::json(nullptr)},
        {"kinetic_to_external_work", kinetic_ratio_json()},
        {"plastic_work",
         {{"distance_um", load_point_distance_m_ * 1e6},
          {"rule",
           "sum of automata.plastic_work over the automata whose centre lies within distance_um "
           "of a cylinder's surface (near_mandrel, near_supports) and over the rest (span); "
           "mirror_of_near_mandrel: the part of span in the mandrel region's mirror image through "
           "the specimen's mid-height (what bending alone gives there)"},
          {"at_peak", at_peak_.is_object() ? at_peak_["plastic_work"] : nlohmann::json(nullptr)},
          {"at_failure", failed_ ? plastic_at_failure_.to_json() : nlohmann::json(nullptr)},
          {"final", plastic_now_.to_json()}}},
        {"load_linearity", linearity()},
        {"load_jump", load_jump()},
        {"load_contact", contact_json()},
        {"fixture", scene::to_json(fixture_)},
        {"program", program_ ? program_summary(*program_, program_text_,
                                               "bending_angle_waypoints_deg", waypoints_deg())
                             : nlohmann::json(nullptr)},
        {"comparison_state", comparison_},
    };
  }

  std::vector<std::string> warnings(const Solver&) const override {
    const KineticRatios k = kinetic_ratios();
    if (!kinetic_guard_ || !(k.max_loading > max_kinetic_ratio_)) return {};
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "not quasi-static: kinetic energy / external work reached %.3g at %.3g deg "
                  "during the loading before the peak, above mca.mass_scaling_max_kinetic_ratio = "
                  "%.3g (mass scaling adds inertia: lower the speed or the scaling; "
                  "docs/theory/mass-scaling.md section 4)",
                  k.max_loading, k.max_loading_angle_deg, max_kinetic_ratio_);
    return {buf};
  }

  void checkpoint_state(StateStream& s) override {
    s.io(max_alpha_);
    s.io(comparison_captured_);
    s.io(stress_map_written_);
    s.io(comparison_);
    s.io(comparison_rows_);
    s.io(next_snapshot_);
    s.io(contact_travel_);
    s.io(force_);
    s.io(alpha_);
    s.io(peak_);
    s.io(alpha_at_peak_);
    s.io(failure_alpha_);
    s.io(energy_);
    s.io(smoothed_);
    s.io(raw_peak_);
    s.io(failed_);
    s.io(curve_);
    s.io(smoothed_curve_);
    s.io(kinetic_samples_);
    s.io(peak_sample_);
    s.io(samples_);
    s.io(tally_);
    s.io(tally_at_failure_);
    s.io(plastic_now_);
    s.io(plastic_at_failure_);
    s.io(at_peak_);
  }

  void write_outputs(const Solver&, const io::StagedOutput& out) const override {
    if (comparison_rows_.empty()) return;
    const auto file = out.file("stress_at_comparison_angle.csv");
    std::ofstream f(file);
    f << "# state at bending angle " << comparison_["bending_angle_deg"].get<double>()
      << " deg (bending.comparison_angle_deg)\n"
      << "x_ref_um,y_ref_um,x_um,y_um,sigma_int_MPa,sxx_MPa,syy_MPa,sxy_MPa,phase,tic_fraction,"
         "particle_id,eq_plastic_strain\n"
      << comparison_rows_;
    io::check_written(f, file);
  }

 private:
  /// A row of series.csv (the order of columns()) at the current angle and force.
  std::vector<double> row(double travel_m, double alpha_beam, double beam_m, long contacts,
                          double sn, const PlasticWorkSplit& plastic) const {
    return {travel_m * 1e6,
            alpha_ / kDeg,
            force_,
            sn,
            double(contacts),
            beam_m * 1e6,
            alpha_beam / kDeg,
            plastic.near_mandrel_J_per_m,
            plastic.near_supports_J_per_m,
            plastic.span_J_per_m};
  }
  std::vector<double> waypoints_deg() const {
    std::vector<double> out;
    for (const auto& st : steps_)
      if (st.kind == VelocityProgram::Step::Kind::Move) out.push_back(st.value);
    return out;
  }

  struct KineticRatios {
    double max_loading = -1, max_loading_angle_deg = 0, max_after = -1;
    bool defined = false;
  };
  /// The kinetic-to-external-work ratio over the run (docs/theory/mass-scaling.md §4): its
  /// maximum during the loading — from the first sample at which the smoothed load reached
  /// kKineticFromLoad of its final peak, to the sample of that peak — and from the same start to
  /// the end of the run (which includes the release of fracture). Earlier, the kinetic energy of
  /// the steady quasi-static motion (the beam following the mandrel, present in a perfectly
  /// quasi-static run) over a work growing as the angle squared dominates: measured at 0.4 m/s,
  /// d = 1 um, 19 % at 10 % of the peak load, 0.8 % at 50 % (ratio 0.7).
  static constexpr double kKineticFromLoad = 0.5;
  KineticRatios kinetic_ratios() const {
    KineticRatios k;
    if (!(peak_ > 0)) return k;
    std::size_t from = kinetic_samples_.size();
    for (std::size_t i = 0; i < kinetic_samples_.size(); ++i)
      if (kinetic_samples_[i].smoothed >= kKineticFromLoad * peak_) {
        from = i;
        break;
      }
    for (std::size_t i = from; i < kinetic_samples_.size(); ++i) {
      const KineticSample& q = kinetic_samples_[i];
      if (q.ratio < 0) continue;
      k.defined = true;
      k.max_after = std::max(k.max_after, q.ratio);
      if (i <= peak_sample_ && q.ratio > k.max_loading) {
        k.max_loading = q.ratio;
        k.max_loading_angle_deg = q.alpha / kDeg;
      }
    }
    return k;
  }
  nlohmann::json kinetic_ratio_json() const {
    const KineticRatios k = kinetic_ratios();
    const auto value = [&](double v) {
      return k.defined && v >= 0 ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    return {{"max_loading", value(k.max_loading)},
            {"max_loading_at_angle_deg", value(k.max_loading >= 0 ? k.max_loading_angle_deg : -1)},
            {"max_after_load_build_up", value(k.max_after)},
            {"from_load_fraction", kKineticFromLoad},
            {"rule",
             "kinetic energy / external work at every observation; max_loading: from the first "
             "sample at which the smoothed load reached from_load_fraction of its peak to the "
             "sample of the peak; max_after_load_build_up: from the same sample to the end"},
            {"guard",
             {{"active", kinetic_guard_},
              {"threshold", max_kinetic_ratio_},
              {"exceeded", kinetic_guard_ && k.max_loading > max_kinetic_ratio_}}}};
  }

  nlohmann::json contact_json() const {
    switch (law_) {
      case CylinderContactLaw::LoadPatch:
        return {{"law", "patch"},
                {"patch_half_width_um", patch_half_width_m_ * 1e6},
                {"patch_stiffness_GPa", patch_stiffness_Pa_ * 1e-9}};
      case CylinderContactLaw::WinklerPad:
        return {{"law", "pad"}, {"pad_stiffness_GPa_per_um", pad_stiffness_Pa_per_m_ * 1e-15}};
      case CylinderContactLaw::AutomatonPenalty:
        break;
    }
    return {{"law", "automaton_penalty"}};
  }

  struct Slopes {
    std::optional<double> initial_by_travel, initial_by_beam;      // σ_f/σ_t per degree
    std::optional<double> stiffness_by_travel, stiffness_by_beam;  // N/m per μm
    nlohmann::json hardening = nullptr;
  };

  /// Slopes of the loading curve (normalised stress per degree of bending angle), by least
  /// squares on the raw curve up to the peak (or the end when there is none):
  ///  * initial: the elastic part, below 30 % of the peak load — against the bending angle of
  ///    the mandrel travel and of the beam deflection, and as force per travel and per beam
  ///    deflection (load-points.md §3);
  ///  * hardening: the part after the knee — from where the load first falls 10 % below the
  ///    initial line, skipping the first quarter of what follows (the knee itself), to the peak.
  ///    Null when the specimen failed before its loading curve bent over (no hardening part).
  Slopes loading_slopes() const {
    const double end = peak_ > 0 && failed_ ? alpha_at_peak_ : alpha_;
    const auto fit = [&](auto&& x_of, auto&& y_of,
                         auto&& take) -> std::optional<std::pair<double, double>> {
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      int n = 0;
      for (const Sample& p : samples_) {
        if (p.alpha > end) break;
        if (!take(p)) continue;
        const double x = x_of(p), y = y_of(p);
        sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
      }
      if (n < 3) return std::nullopt;
      const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
      return std::pair{slope, (sy - slope * sx) / n};
    };
    const auto elastic = [&](const Sample& p) { return p.sn > 0 && p.sn < 0.3 * peak_; };
    const auto sn = [](const Sample& p) { return p.sn; };
    const auto force = [](const Sample& p) { return p.force_N_per_m; };
    Slopes out;
    const auto initial = fit([](const Sample& p) { return p.alpha / kDeg; }, sn, elastic);
    if (!initial) return out;
    const auto [s0, c0] = *initial;
    out.initial_by_travel = s0;
    if (const auto b = fit([](const Sample& p) { return p.alpha_beam / kDeg; }, sn, elastic))
      out.initial_by_beam = b->first;
    if (const auto k = fit([](const Sample& p) { return p.travel_m * 1e6; }, force, elastic))
      out.stiffness_by_travel = k->first;
    if (const auto k = fit([](const Sample& p) { return p.beam_m * 1e6; }, force, elastic))
      out.stiffness_by_beam = k->first;
    double knee = -1;
    for (const Sample& p : samples_) {
      if (p.alpha > end) break;
      if (p.sn > 0.3 * peak_ && p.sn < 0.9 * (s0 * p.alpha / kDeg + c0)) {
        knee = p.alpha;
        break;
      }
    }
    if (knee < 0) return out;
    const double from = knee + 0.25 * (end - knee);
    const auto hardening = fit([](const Sample& p) { return p.alpha / kDeg; }, sn,
                               [&](const Sample& p) { return p.alpha >= from; });
    if (hardening) out.hardening = hardening->first;
    return out;
  }

  /// Normalised stress at bending angle `alpha` (linear between samples); none beyond the run.
  std::optional<double> load_at(double alpha) const {
    for (std::size_t k = 1; k < samples_.size(); ++k) {
      const Sample &a = samples_[k - 1], &b = samples_[k];
      if (b.alpha < alpha) continue;
      const double t = b.alpha > a.alpha ? (alpha - a.alpha) / (b.alpha - a.alpha) : 1.0;
      return a.sn + t * (b.sn - a.sn);
    }
    return std::nullopt;
  }

  /// Straightness of the load curve over 0.1–1° (load-points.md §5): a least-squares line of
  /// σ_f/σ_t against the bending angle over the samples in that range, its R², and the largest
  /// deviation of a sample from it as a fraction of the load at 1°. Null when the run did not
  /// reach 1°.
  nlohmann::json linearity() const {
    constexpr double from = 0.1, to = 1.0;
    const auto at_end = load_at(to * kDeg);
    if (!at_end || !(*at_end > 0)) return nullptr;
    std::vector<std::pair<double, double>> xy;
    for (const Sample& p : samples_)
      if (p.alpha >= from * kDeg && p.alpha <= to * kDeg) xy.emplace_back(p.alpha / kDeg, p.sn);
    const auto line = fit_straight_line(xy);
    if (!line) return nullptr;
    double worst = 0;
    for (const auto& [x, y] : xy)
      worst = std::max(worst, std::abs(y - (line->slope * x + line->intercept)));
    return {{"range_deg", {from, to}},
            {"r2", line->r_squared},
            {"max_deviation_fraction", worst / *at_end},
            {"slope_per_deg", line->slope},
            {"samples", line->points},
            {"load_at_1deg_normalized", *at_end}};
  }

  /// Largest jump of the load over 0–1° (bending_gauges.hpp, load-points.md §5) as a fraction of
  /// the load at 1°. Null when the run did not reach 1°.
  nlohmann::json load_jump() const {
    const auto at_end = load_at(1.0 * kDeg);
    if (!at_end || !(*at_end > 0)) return nullptr;
    std::vector<std::pair<double, double>> xy;
    for (const Sample& p : samples_) xy.emplace_back(p.alpha / kDeg, p.sn);
    const auto [jump, at] = largest_jump(xy, 0.0, 1.0);
    return {{"largest_fraction_of_load_at_1deg", jump / *at_end},
            {"at_angle_deg", at},
            {"rule",
             "max over consecutive samples in 0-1 deg of |dF_k - (dF_(k-1) + dF_(k+1))/2| / "
             "F(1 deg)"}};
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
      std::snprintf(buf, sizeof buf, "%.5f,%.5f,%.5f,%.5f,%.6g,%.6g,%.6g,%.6g,%d,%.4f,%d,%.6g\n",
                    a.ref_x[i] * 1e6, a.ref_y[i] * 1e6, (a.ref_x[i] + a.ux[i]) * 1e6,
                    (a.ref_y[i] + a.uy[i]) * 1e6, sigma[i] * 1e-6, a.sxx[i] * 1e-6, a.syy[i] * 1e-6,
                    a.sxy[i] * 1e-6, int(a.phase[i]), double(a.tic_fraction[i]), a.particle[i],
                    a.eq_plastic_strain[i]);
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

  static constexpr LoadProgramLimits kProgramLimits{0.0, 90.0};
  std::string program_text_, program_origin_;
  std::vector<VelocityProgram::Step> steps_;  ///< waypoints in degrees
  std::shared_ptr<VelocityProgram> program_;  ///< in mandrel travel
  double max_alpha_ = 0;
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
  std::vector<std::pair<std::string, double>> scheduled_snapshot_deg_;  ///< label, angle (deg)
  std::size_t next_snapshot_ = 0;
  double normalising_stress_Pa_ = 1;
  std::size_t mandrel_index_ = 0;
  double contact_travel_ = -1;
  double force_ = 0, alpha_ = 0, peak_ = 0, alpha_at_peak_ = 0;
  double failure_alpha_ = -1, energy_ = 0;
  double smoothing_rad_ = 0.25 * kDeg, smoothed_ = 0, raw_peak_ = 0;
  bool failed_ = false;
  std::vector<std::pair<double, double>> curve_;
  // Load points and the beam's own deflection (load-points.md).
  struct Sample {
    double alpha, alpha_beam, travel_m, beam_m, force_N_per_m, sn;
  };
  struct SmoothedSample {
    double alpha, value;
    long broken;
  };
  std::vector<SmoothedSample> smoothed_curve_;
  struct KineticSample {
    double alpha, smoothed, ratio;  ///< ratio < 0: no external work yet
  };
  std::vector<KineticSample> kinetic_samples_;
  std::size_t peak_sample_ = 0;
  bool kinetic_guard_ = false;
  double max_kinetic_ratio_ = 0.05;
  std::vector<Sample> samples_;
  CylinderContactLaw law_ = CylinderContactLaw::LoadPatch;
  double pad_stiffness_Pa_per_m_ = 0, patch_half_width_m_ = 0, patch_stiffness_Pa_ = 0;
  double load_point_distance_m_ = 3e-6;
  BeamDeflectionGauge beam_gauge_;
  PlasticWorkGauge plastic_gauge_;
  BreakTally tally_, tally_at_failure_;
  PlasticWorkSplit plastic_now_, plastic_at_failure_;
  nlohmann::json at_peak_ = nullptr;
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
  s.text("bending.program", "",
         "Load program (docs/theory/load-programs.md): bending angles visited in turn at "
         "bending.velocity_m_per_s, holds and repeats, e.g. '2, 1, hold 0.5 us, 3'; reversals, "
         "stops and starts take bending.ramp_time_us (half-cosine; 0: at once); the run ends "
         "with the program (or at bending.max_angle_deg, or failure); absent: monotonic")
      .optional();
  // The load points (docs/theory/load-points.md).
  scene::declare_load_contact_parameters(s);
  s.real("bending.load_point_distance_um", 3.0, 0.0, 1e5, "um",
         "Plastic work of automata within this distance of a cylinder's surface is reported as "
         "the load points', the rest as the span's");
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
