// Uniaxial tension or compression between flat grips (at a constant rate, or following a
// load–unload–reload program of grip strains), and the patch test under prescribed affine
// boundary motion.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cermet/io/errors.hpp"

#include "cermet/mca/load_program.hpp"
#include "cermet/mca/scenario.hpp"
#include "cermet/mca/scenarios.hpp"
#include "cermet/mca/state_stream.hpp"
#include "cermet/mca/uniaxial.hpp"
#include "cermet/mixture/stress_measures.hpp"

namespace cermet::mca {

namespace {

class UniaxialScenario : public Scenario {
 public:
  explicit UniaxialScenario(const io::Parameters& p)
      : tension_(p.text("uniaxial.mode") == "tension"),
        velocity_(p.real("uniaxial.velocity_m_per_s")),
        grip_width_m_(p.real("uniaxial.grip_width_um") * 1e-6),
        max_strain_(p.real("uniaxial.max_strain")),
        ramp_s_(p.real("uniaxial.ramp_time_ns") * 1e-9),
        failure_drop_(p.real("uniaxial.failure_drop")) {
    if (!p.has("uniaxial.program")) return;
    program_text_ = p.text("uniaxial.program");
    try {
      steps_ = parse_load_program(program_text_, kProgramLimits);
    } catch (const std::invalid_argument& e) {
      p.fail("uniaxial.program", e.what(), load_program_form(kProgramLimits, "(grip strain)"));
    }
    // The grips are automata with mass: a jump of their speed after the start (a stop, restart or
    // reversal without transition) gives or takes their kinetic energy outside the work the
    // ledger books (docs/theory/load-programs.md §4).
    if (!(ramp_s_ > 0))
      p.fail("uniaxial.ramp_time_ns", "0 with uniaxial.program (its transitions need a time)",
             "(0, 1e9] ns with uniaxial.program; 0 only for the constant-rate test");
    program_origin_ = p.origin("uniaxial.program");
  }

  std::string name() const override {
    return tension_ ? "uniaxial tension" : "uniaxial compression";
  }

  void setup(Model& model, SolverSettings& settings) override {
    attach_uniaxial_grips(model, {grip_width_m_, velocity_, tension_});
    settings.load_ramp_time_s = ramp_s_;
    double xmin = 1e300, xmax = -1e300;
    for (double x : model.automata.ref_x) xmin = std::min(xmin, x), xmax = std::max(xmax, x);
    length_m_ = xmax - xmin;
    if (steps_.empty()) return;
    // Grip strain = change of the grips' distance over the distance of the outermost automata;
    // each grip moves at half the separation speed (docs/theory/load-programs.md §2).
    try {
      program_ = std::make_shared<VelocityProgram>(
          VelocityProgram::from_steps(steps_, velocity_ / length_m_, ramp_s_));
    } catch (const std::invalid_argument& e) {
      throw io::InputError(io::input_message(
          program_origin_, "uniaxial.program", e.what(),
          load_program_sequence_form(kProgramLimits, "(grip strain)", "uniaxial.ramp_time_ns")));
    }
    settings.velocity_program = program_;
  }
  void start(const Solver& s) override {
    gauge_ = std::make_unique<UniaxialGauge>(s.model());
    const auto& a = s.model().automata;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a.group[i] == kLeftGrip && left_grip_ < 0) left_grip_ = long(i);
      if (a.group[i] == kRightGrip && right_grip_ < 0) right_grip_ = long(i);
    }
  }

  double expected_duration_s(const Solver&) const override {
    if (program_) return program_->end_time_s();
    return max_strain_ * length_m_ / velocity_ + 0.5 * ramp_s_;
  }
  std::vector<std::string> columns() const override {
    return {"axial_strain", "lateral_strain", "stress_grips_MPa", "stress_tensor_MPa",
            "grip_strain"};
  }
  std::vector<double> observe(const Solver& s) override {
    last_ = gauge_->read(s);
    const auto& a = s.model().automata;
    // In the mode's sense (positive = tension for tension, approach for compression).
    grip_strain_ = (tension_ ? 1.0 : -1.0) *
                   (a.ux[std::size_t(right_grip_)] - a.ux[std::size_t(left_grip_)]) / length_m_;
    // Virgin loading: the grips are as far along the mode's sense as they have ever been (a
    // program's unloading and reloading below that are not failure, nor the elastic fit).
    const bool virgin = grip_strain_ >= max_grip_strain_;
    max_grip_strain_ = std::max(max_grip_strain_, grip_strain_);
    if (!virgin) unloaded_ = true;
    const double sigma = tension_ ? last_.stress_Pa : -last_.stress_Pa;
    if (sigma > peak_) {
      peak_ = sigma;
      strain_at_peak_ = std::abs(last_.axial_strain);
    }
    // Apparent modulus: least-squares slope over 1e-4 ≤ |ε| ≤ 5e-4 of the first loading, elastic
    // for both phases (NiCr yields at 1.7e-3, TiC breaks at 4.4e-3).
    const double e = std::abs(last_.axial_strain);
    if (!unloaded_ && e >= 1e-4 && e <= 5e-4) {
      fit_[0] += last_.axial_strain;
      fit_[1] += last_.stress_Pa;
      fit_[2] += last_.axial_strain * last_.axial_strain;
      fit_[3] += last_.axial_strain * last_.stress_Pa;
      fit_[4] += 1;
      if (fit_[4] >= 2)
        apparent_modulus_ =
            (fit_[4] * fit_[3] - fit_[0] * fit_[1]) / (fit_[4] * fit_[2] - fit_[0] * fit_[0]);
    }
    if (virgin && !s.breaks().empty() && sigma < (1.0 - failure_drop_) * peak_) failed_ = true;
    return {last_.axial_strain, last_.lateral_strain, last_.stress_Pa / 1e6,
            last_.mean_tensor_sxx_Pa / 1e6, grip_strain_};
  }
  double progress(const Solver& s) const override {
    if (program_) return std::min(1.0, s.time_s() / program_->end_time_s());
    return std::min(1.0, std::abs(last_.axial_strain) / max_strain_);
  }
  bool finished(const Solver& s) const override { return failed_ || progress(s) >= 1.0; }
  std::string status(const Solver& s) const override {
    char buf[160];
    std::snprintf(buf, sizeof buf, "strain %.4f, stress %.1f MPa, broken %zu", last_.axial_strain,
                  last_.stress_Pa / 1e6, s.breaks().size());
    return buf;
  }
  nlohmann::json results(const Solver& s) const override {
    return {{"peak_stress_MPa", peak_ / 1e6},
            {"strain_at_peak", strain_at_peak_},
            {"apparent_modulus_GPa", apparent_modulus_ / 1e9},
            {"final_axial_strain", last_.axial_strain},
            {"final_lateral_strain", last_.lateral_strain},
            {"failed", failed_},
            {"stop_rule", failed_    ? "stress fell below (1 - uniaxial.failure_drop) x peak after "
                                       "bonds broke"
                          : program_ ? "uniaxial.program completed"
                                     : "uniaxial.max_strain reached"},
            {"program", program_json()},
            {"effective_height_um", gauge_->effective_height_m() * 1e6},
            {"broken_bonds", s.breaks().size()}};
  }
  void checkpoint_state(StateStream& s) override {
    s.io(last_);
    s.io(grip_strain_);
    s.io(max_grip_strain_);
    s.io(unloaded_);
    s.io(peak_);
    s.io(strain_at_peak_);
    s.io(apparent_modulus_);
    s.io(fit_);
    s.io(failed_);
  }

 private:
  nlohmann::json program_json() const {
    if (!program_) return nullptr;
    return program_summary(*program_, program_text_, "grip_strain_waypoints",
                           program_->waypoints());
  }

  bool tension_;
  double velocity_, grip_width_m_, max_strain_, ramp_s_, failure_drop_;
  static constexpr LoadProgramLimits kProgramLimits{-1.0, 1.0};
  std::string program_text_, program_origin_;
  std::vector<VelocityProgram::Step> steps_;
  std::shared_ptr<VelocityProgram> program_;
  double length_m_ = 0;
  long left_grip_ = -1, right_grip_ = -1;
  double grip_strain_ = 0, max_grip_strain_ = 0;
  bool unloaded_ = false;
  std::unique_ptr<UniaxialGauge> gauge_;
  UniaxialGauge::Reading last_;
  double peak_ = 0, strain_at_peak_ = 0, apparent_modulus_ = 0;
  double fit_[5] = {0, 0, 0, 0, 0};  // Σx, Σy, Σx², Σxy, n
  bool failed_ = false;
};

/// Patch test under boundary motion: automata with fewer than six bonds move with the affine
/// velocity field of the target strain (ramped); the interior is free. At the end the interior
/// must carry Hooke's stress for that strain; the result is the largest relative deviation.
class PatchScenario : public Scenario {
 public:
  explicit PatchScenario(const io::Parameters& p)
      : exx_(p.real("patch.strain_xx")),
        eyy_(p.real("patch.strain_yy")),
        exy_(p.real("patch.strain_xy")),
        duration_s_(p.real("patch.duration_ns") * 1e-9) {}

  std::string name() const override { return "patch test"; }
  void setup(Model& m, SolverSettings& st) override {
    auto& a = m.automata;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const int links = int(a.slot_begin[i + 1] - a.slot_begin[i]);
      if (links == 6) continue;
      a.motion[i] = kPrescribedX | kPrescribedY | kFixedSpin;
      // v = ε̇·X with ε̇ = ε/T (the half-cosine ramp over the whole duration integrates to T/2:
      // double the rate so the boundary arrives at ε).
      const double f = 2.0 / duration_s_;
      a.prescribed_vx[i] = f * (exx_ * a.ref_x[i] + exy_ * a.ref_y[i]);
      a.prescribed_vy[i] = f * (exy_ * a.ref_x[i] + eyy_ * a.ref_y[i]);
    }
    st.load_ramp_time_s = duration_s_;
    st.effects.damping = true;  // quasi-static relaxation of the interior
    if (st.damping_per_s <= 0) st.damping_per_s = 2.0 / duration_s_;
  }
  double expected_duration_s(const Solver&) const override { return duration_s_; }
  std::vector<std::string> columns() const override { return {"max_relative_deviation"}; }
  std::vector<double> observe(const Solver& s) override {
    deviation_ = deviation(s);
    return {deviation_};
  }
  double progress(const Solver& s) const override {
    return std::min(1.0, s.time_s() / duration_s_);
  }
  bool finished(const Solver& s) const override { return s.time_s() >= duration_s_; }
  std::string status(const Solver&) const override {
    char buf[96];
    std::snprintf(buf, sizeof buf, "max deviation from Hooke %.2e", deviation_);
    return buf;
  }
  nlohmann::json results(const Solver& s) const override {
    return {{"max_relative_deviation_interior", deviation(s)},
            {"note",
             "interior automata (six bonds) vs Hooke's law for the boundary strain; "
             "finite-duration dynamics leave a residue that shrinks with patch.duration_ns"}};
  }
  void checkpoint_state(StateStream& s) override { s.io(deviation_); }

 private:
  double deviation(const Solver& s) const {
    const Model& m = s.model();
    const auto& a = m.automata;
    const auto& mat = m.materials.front();
    const double lf = s.load_factor();
    // Strain reached so far: the boundary moved by ∫v dt; exact at the end of the ramp.
    const double frac = lf >= 1.0 ? 1.0 : 0.0;
    const double E = mat.youngs_modulus_Pa, nu = mat.poisson_ratio, G = mat.shear_modulus_Pa;
    double sxx, syy;
    if (m.plane == scene::PlaneModel::PlaneStress) {
      sxx = E / (1 - nu * nu) * (exx_ + nu * eyy_);
      syy = E / (1 - nu * nu) * (eyy_ + nu * exx_);
    } else {
      const double lam = E * nu / ((1 + nu) * (1 - 2 * nu));
      sxx = (lam + 2 * G) * exx_ + lam * eyy_;
      syy = (lam + 2 * G) * eyy_ + lam * exx_;
    }
    const double sxy = 2 * G * exy_;
    const double scale = std::abs(sxx) + std::abs(syy) + std::abs(sxy);
    if (frac == 0.0 || scale == 0.0) return 1.0;
    double worst = 0;
    const auto six = [&](std::size_t i) { return a.slot_begin[i + 1] - a.slot_begin[i] == 6; };
    for (std::size_t i = 0; i < a.size(); ++i) {
      // Deep interior: the automaton and its neighbours have six bonds (next to the boundary the
      // neighbours' mean-stress increments differ: a surface effect, not a patch-test failure).
      if (!six(i)) continue;
      bool deep = true;
      for (std::uint32_t sl = a.slot_begin[i]; sl < a.slot_begin[i + 1] && deep; ++sl) {
        const std::uint32_t k = a.slots[sl] & kSlotIndexMask;
        deep = six(m.pairs.i[k]) && six(m.pairs.j[k]);
      }
      if (!deep) continue;
      worst = std::max({worst, std::abs(a.sxx[i] - sxx) / scale, std::abs(a.syy[i] - syy) / scale,
                        std::abs(a.sxy[i] - sxy) / scale});
    }
    return worst;
  }
  double exx_, eyy_, exy_, duration_s_;
  double deviation_ = 1.0;
};

}  // namespace

void declare_uniaxial_parameters(io::ParameterSchema& s) {
  s.choice("uniaxial.mode", "tension", {"tension", "compression"}, "Grips separate or approach");
  s.real("uniaxial.velocity_m_per_s", 1.0, 0.0, 1e3, "m/s", "Grip separation speed", true);
  s.real("uniaxial.grip_width_um", 0.3, 0.0, 1e4, "um", "Width of each grip zone", true);
  s.real("uniaxial.max_strain", 0.02, 0.0, 1.0, "",
         "Stop at this axial gauge strain (constant rate; not used with uniaxial.program)", true);
  s.text("uniaxial.program", "",
         "Load program (docs/theory/load-programs.md): grip strains (grip distance change over "
         "the length between the outermost automata, positive in the mode's sense) visited in "
         "turn at uniaxial.velocity_m_per_s, holds and repeats, e.g. '0.01, hold 200 ns, 0.0082, "
         "repeat 3'; reversals, stops and starts take uniaxial.ramp_time_ns (half-cosine); "
         "absent: constant rate to uniaxial.max_strain")
      .optional();
  s.real("uniaxial.ramp_time_ns", 20.0, 0.0, 1e9, "ns", "Half-cosine ramp of the grip speed");
  s.real("uniaxial.failure_drop", 0.5, 0.0, 1.0, "",
         "Stop when, after bonds broke, the stress fell by this fraction of its peak", true);
  s.real("patch.strain_xx", 1e-4, -0.1, 0.1, "", "Target strain xx of the boundary motion");
  s.real("patch.strain_yy", -0.5e-4, -0.1, 0.1, "", "Target strain yy");
  s.real("patch.strain_xy", 0.3e-4, -0.1, 0.1, "", "Target (tensor) shear strain xy");
  s.real("patch.duration_ns", 50.0, 0.0, 1e9, "ns", "Duration of the boundary motion", true);
}

std::unique_ptr<Scenario> make_uniaxial_scenario(const io::Parameters& p) {
  return std::make_unique<UniaxialScenario>(p);
}
std::unique_ptr<Scenario> make_patch_scenario(const io::Parameters& p) {
  return std::make_unique<PatchScenario>(p);
}

}  // namespace cermet::mca
