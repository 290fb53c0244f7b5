// The MCA time step. Formulation: docs/theory/mca-formulation.md, after Psakhie, Shilko, Smolin et
// al., "Movable cellular automata method", Frattura ed Integrità Strutturale 24 (2013) 26–59 and
// Comput. Mech. (2015), with the corrections docs/theory/mca-formulation.md records (D = 3ν/(1+ν);
// σ_mean increments from the current step's side strains, option (b) — the lagged form is
// unconditionally unstable).
#include "cermet/mca/solver.hpp"
#include "cermet/mca/stability.hpp"
#include "cermet/mca/state_stream.hpp"
#include "cermet/mca/wavefront.hpp"
#include "stages/lattice_kernels.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cermet/io/errors.hpp"
#include "cermet/mixture/j2_return.hpp"
#include "cermet/mixture/pair_strength.hpp"
#include "cermet/mixture/stress_measures.hpp"

namespace cermet::mca {

const char* to_string(Phase p) {
  static const char* names[] = {"drift",       "kinematics",  "mean stress", "pair update",
                                "automata",    "bond forces", "contacts",    "rigid bodies",
                                "gather+kick", "grips",       "fracture"};
  return names[int(p)];
}

namespace {

template <bool Plastic, bool Fracture, bool Rotation, bool PlaneStrain>
struct Flags {
  static constexpr bool plastic = Plastic;
  static constexpr bool fracture = Fracture;
  static constexpr bool rotation = Rotation;
  static constexpr bool plane_strain = PlaneStrain;
};

/// Runs fn(chunk) over the sweep's chunks [0, count), contiguous per thread. Each automaton is
/// computed by one thread from data no other thread writes, and always by the same compiled code
/// over the same runs (the `if` clause keeps the serial run on the OpenMP-outlined path), so
/// results are bitwise identical for any thread count.
template <class Fn>
void parallel_chunks(std::size_t count, int threads, Fn&& fn) {
#pragma omp parallel for num_threads(threads) if (threads > 1 && count > 1) schedule(static)
  for (long c = 0; c < long(count); ++c) fn(std::size_t(c));
}

class PhaseTimer {
 public:
  explicit PhaseTimer(double& slot) : slot_(slot), start_(std::chrono::steady_clock::now()) {}
  ~PhaseTimer() {
    slot_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double& slot_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

/// The unit-stride runs of the sweep's chunks (stages/lattice_runs.hpp) and the zero runs that
/// missing faces read.
struct LatticeRuns {
  std::vector<stages::PairRun> pair;
  std::vector<stages::FaceRun> face;
  std::vector<std::size_t> pair_begin, face_begin;  ///< per chunk, chunk_count + 1 offsets
  std::vector<double> zeros;
  std::vector<std::uint8_t> zero_states;
  std::vector<std::uint8_t> needs_finish;  ///< per pair, set by stages::linked_bond_forces

  std::pair<const stages::PairRun*, const stages::PairRun*> pair_runs(std::size_t chunk) const {
    return {pair.data() + pair_begin[chunk], pair.data() + pair_begin[chunk + 1]};
  }
  std::pair<const stages::FaceRun*, const stages::FaceRun*> face_runs(std::size_t chunk) const {
    return {face.data() + face_begin[chunk], face.data() + face_begin[chunk + 1]};
  }
};

namespace {

/// The averaged-stress view of the state (stages::averaged_stress).
stages::FaceStressView face_stress_view(AutomatonArrays& a, const PairArrays& p,
                                        const LatticeRuns& runs) {
  return {p.state.data(), p.q_i.data(),   p.q_j.data(),      p.nx.data(),
          p.ny.data(),    p.sigma.data(), p.tau.data(),      a.sxx.data(),
          a.syy.data(),   a.sxy.data(),   runs.zeros.data(), runs.zero_states.data()};
}

inline double harmonic(double a, double b) { return 2.0 * a * b / (a + b); }

/// Elastic state of a linked pair, from its forces. The implemented forces derive from the
/// potential (per pair, with Q = q_i·G_j + q_j·G_i and e the elastic elongation of the pair)
///   V = S·G_i·G_j·(e² + l²)/Q  +  Σ_automata ½·Ω·D·σ_mean²/K_eff,
/// in which σ_mean is built from the stiffness-split side strains ê_i = e·G_j/Q (the predictor of
/// the step). Inverting σ = 2·G_i·G_j·e/Q + B, B = (D_i·σm_i·q_i·G_j + D_j·σm_j·q_j·G_i)/Q,
/// gives e from the state, so the stored energy is a state function.
struct PairElasticState {
  double elongation_m;    ///< e
  double slip_m;          ///< l, from τ = 2·G_i·G_j·l/Q
  double energy_J_per_m;  ///< S·G_i·G_j·(e² + l²)/Q
};

/// The terms of the pair potential that depend on the pair's geometry and materials only, with
/// one division (the ledger's elastic term and the energy a breaking bond takes along).
class PairEnergyForm {
 public:
  PairEnergyForm(const KernelMaterial& mi, const KernelMaterial& mj, double qi, double qj,
                 double S) {
    const double gi = mi.shear_modulus_Pa, gj = mj.shear_modulus_Pa;
    const double Q = qi * gj + qj * gi;
    const double inv_Q = 1.0 / Q;
    inv_k_ = 0.5 * Q * mi.inv_shear_modulus * mj.inv_shear_modulus;
    ci_ = mi.mean_coupling * qi * gj * inv_Q;
    cj_ = mj.mean_coupling * qj * gi * inv_Q;
    scale_ = S * gi * gj * inv_Q;
  }
  PairElasticState state(double sigma, double tau, double mean_i, double mean_j) const {
    PairElasticState st;
    st.elongation_m = (sigma - (ci_ * mean_i + cj_ * mean_j)) * inv_k_;
    st.slip_m = tau * inv_k_;
    st.energy_J_per_m = scale_ * (st.elongation_m * st.elongation_m + st.slip_m * st.slip_m);
    return st;
  }

 private:
  double inv_k_, ci_, cj_, scale_;  // 1/k = Q/(2·G_i·G_j), B = c_i·σm_i + c_j·σm_j, S·G_i·G_j/Q
};

inline PairElasticState pair_elastic_state(const KernelMaterial& mi, const KernelMaterial& mj,
                                           double qi, double qj, double sigma, double tau,
                                           double mean_i, double mean_j, double S) {
  return PairEnergyForm(mi, mj, qi, qj, S).state(sigma, tau, mean_i, mean_j);
}

/// Volumetric part of the potential of one automaton, ½·Ω·D·σ_mean²/K_eff.
inline double volumetric_energy(const KernelMaterial& m, double mean_stress, double area) {
  return 0.5 * area * m.mean_coupling * mean_stress * mean_stress / m.mean_modulus_Pa;
}

/// The load patch of a cylinder (docs/theory/load-points.md §2): the shoe's mean penetration
/// δ̄ = Σψ_i·δ_i/Σψ_i over its candidates and the exact gradient of ½·K·δ̄² on each of them, added
/// to the automata's external forces (in candidate order) and, opposite, to the cylinder's.
void push_with_load_patch(RigidCylinder& cyl, const AutomatonArrays& a, double half_size_m,
                          std::vector<double>& ext_fx, std::vector<double>& ext_fy,
                          std::vector<std::uint32_t>& touched) {
  const double nx0 = cyl.inward_x, ny0 = cyl.inward_y, tx0 = -ny0, ty0 = nx0;
  const double w = cyl.patch_half_width_m, reach = cyl.radius_m + half_size_m;
  double sum_w = 0, sum_wd = 0;
  for (const std::uint32_t i : cyl.candidates) {
    const double X = a.ref_x[i] + a.ux[i] - cyl.centre_x_m;
    const double Y = a.ref_y[i] + a.uy[i] - cyl.centre_y_m;
    const double psi = patch_weight((tx0 * X + ty0 * Y) / w).value;
    sum_w += psi;
    sum_wd += psi * (reach - (nx0 * X + ny0 * Y));
  }
  const double mean = sum_w > 0 ? sum_wd / sum_w : 0.0;  // δ̄
  if (!(mean > 0)) return;
  const double scale = cyl.patch_stiffness_Pa * mean / sum_w;
  for (const std::uint32_t i : cyl.candidates) {
    const double X = a.ref_x[i] + a.ux[i] - cyl.centre_x_m;
    const double Y = a.ref_y[i] + a.uy[i] - cyl.centre_y_m;
    const PatchWeight psi = patch_weight((tx0 * X + ty0 * Y) / w);
    if (psi.value == 0.0 && psi.slope == 0.0) continue;
    const double excess = reach - (nx0 * X + ny0 * Y) - mean;  // δ_i − δ̄
    const double fn = scale * psi.value, ft = -scale * excess * psi.slope / w;
    const double fx = fn * nx0 + ft * tx0, fy = fn * ny0 + ft * ty0;
    ++cyl.contacts;
    touched.push_back(i);
    ext_fx[i] += fx;
    ext_fy[i] += fy;
    cyl.force_x_N_per_m -= fx;
    cyl.force_y_N_per_m -= fy;
  }
  cyl.contact_energy_J_per_m = 0.5 * cyl.patch_stiffness_Pa * mean * mean;
}

}  // namespace

// ------------------------------------------------------------------------------- construction --

Solver::Solver(Model& model, const SolverSettings& settings) : model_(model), settings_(settings) {
  if (!(settings_.time_step_safety > 0))
    throw io::InputError(io::input_message("scene", "mca.time_step_safety", "not positive",
                                           "(0, " + std::to_string(kMaxSafety) + "]"));
  // The scene keeps a margin below this (check_time_step_safety); beyond it the fastest spin mode
  // is unstable for certain.
  if (const double limit = std::min(kMaxSafety, rotational_limit_safety(model_));
      settings_.time_step_safety > limit) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "time step too large: safety factor k = %.3g exceeds the stability limit %.3g of "
                  "the spin mode of these materials (dt = k d / c_max; "
                  "docs/theory/integration.md section 2); use k <= %.3g (default 0.25)",
                  settings_.time_step_safety, limit, kStabilityMargin * limit);
    throw io::NumericalError(buf);
  }
  const double c = model_.time_step_wave_speed_m_per_s();  // docs/theory/mass-scaling.md
  dt_ = settings_.time_step_safety * model_.geometry().size_m / c;
  const bool plane_strain = model_.plane == scene::PlaneModel::PlaneStrain;
  for (const auto& m : model_.materials) any_plastic_ = any_plastic_ || m.plastic;
  const Effects& e = settings_.effects;
  // Plasticity costs nothing when no material can yield.
  const bool plastic = e.plasticity && any_plastic_;
  const int code =
      (plastic ? 8 : 0) | (e.fracture ? 4 : 0) | (e.rotation ? 2 : 0) | (plane_strain ? 1 : 0);
#define CERMET_KERNEL(C, P, F, R, S)                 \
  case C:                                            \
    kernel_ = &Solver::step_impl<Flags<P, F, R, S>>; \
    break;
  switch (code) {
    CERMET_KERNEL(0, false, false, false, false)
    CERMET_KERNEL(1, false, false, false, true)
    CERMET_KERNEL(2, false, false, true, false)
    CERMET_KERNEL(3, false, false, true, true)
    CERMET_KERNEL(4, false, true, false, false)
    CERMET_KERNEL(5, false, true, false, true)
    CERMET_KERNEL(6, false, true, true, false)
    CERMET_KERNEL(7, false, true, true, true)
    CERMET_KERNEL(8, true, false, false, false)
    CERMET_KERNEL(9, true, false, false, true)
    CERMET_KERNEL(10, true, false, true, false)
    CERMET_KERNEL(11, true, false, true, true)
    CERMET_KERNEL(12, true, true, false, false)
    CERMET_KERNEL(13, true, true, false, true)
    CERMET_KERNEL(14, true, true, true, false)
    CERMET_KERNEL(15, true, true, true, true)
  }
#undef CERMET_KERNEL
  const std::size_t n = model_.automaton_count();
  ext_fx_.assign(n, 0.0);
  ext_fy_.assign(n, 0.0);
  ext_torque_.assign(n, 0.0);
  ux_at_rebuild_.assign(n, 0.0);
  uy_at_rebuild_.assign(n, 0.0);
  // Chunks of the fused sweep: whole lattice rows, at least min_chunk_automata of them
  // (wavefront.hpp). A pair joins a row to itself or to the next, so a pair's automata lie in
  // its chunk or the next; the pairs are stored row by row (docs/theory/kernel-layout.md §1), so
  // each chunk's pairs are contiguous. The chunks do not depend on the thread count (results must
  // not either).
  const PairArrays& pairs = model_.pairs;
  const HexLattice& lattice = model_.lattice;
  std::vector<std::int32_t> row(n);
  for (std::size_t i = 0; i < n; ++i) {
    row[i] = std::int32_t(
        std::lround((model_.automata.ref_y[i] - lattice.y0_m) / lattice.geometry.row_spacing_m()));
    if (i > 0 && row[i] < row[i - 1])
      throw std::logic_error("cermet: automata must be numbered row by row");
  }
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::int32_t ri = row[pairs.i[k]], rj = row[pairs.j[k]];
    if (pairs.j[k] <= pairs.i[k] || rj < ri || rj > ri + 1 || (k > 0 && ri < row[pairs.i[k - 1]]))
      throw std::logic_error("cermet: pairs must be stored row by row with i < j");
  }
  const std::size_t min_chunk = std::max<std::size_t>(1, settings_.min_chunk_automata);
  chunk_begin_.assign(1, 0);
  for (std::size_t i = 1; i < n; ++i)
    if (row[i] != row[i - 1] && i - chunk_begin_.back() >= min_chunk) chunk_begin_.push_back(i);
  chunk_begin_.push_back(n);
  chunk_count_ = chunk_begin_.size() - 1;
  pair_chunk_begin_.assign(chunk_count_ + 1, pairs.size());
  for (std::size_t ch = 0, k = 0; ch < chunk_count_; ++ch) {
    while (k < pairs.size() && pairs.i[k] < chunk_begin_[ch]) ++k;
    pair_chunk_begin_[ch] = k;
  }
  // Unit-stride runs of each chunk (stages/lattice_runs.hpp).
  const auto cap = std::uint32_t(std::max<std::size_t>(1, settings_.max_run_length));
  runs_ = std::make_unique<LatticeRuns>();
  LatticeRuns& runs = *runs_;
  runs.pair_begin.assign(1, 0);
  runs.face_begin.assign(1, 0);
  std::size_t longest = 1;
  for (std::size_t ch = 0; ch < chunk_count_; ++ch) {
    const auto pr = stages::cap_length(
        stages::pair_runs(pairs, pair_chunk_begin_[ch], pair_chunk_begin_[ch + 1]), cap);
    const auto fr = stages::cap_length(
        stages::face_runs(model_.automata, chunk_begin_[ch], chunk_begin_[ch + 1]), cap);
    runs.pair.insert(runs.pair.end(), pr.begin(), pr.end());
    runs.face.insert(runs.face.end(), fr.begin(), fr.end());
    runs.pair_begin.push_back(runs.pair.size());
    runs.face_begin.push_back(runs.face.size());
    for (const auto& r : fr) longest = std::max<std::size_t>(longest, r.length);
  }
  runs.zeros.assign(longest, 0.0);
  runs.zero_states.assign(longest, std::uint8_t(PairState::Linked));
  runs.needs_finish.assign(pairs.size(), 0);
  chunk_breaks_.resize(chunk_count_);
  update_surface_set();
  chunk_move2_.assign(chunk_count_, 0.0);
  wavefront_ = std::make_unique<Wavefront>(
      std::vector<StageKind>{StageKind::Automaton, StageKind::Pair, StageKind::Automaton,
                             StageKind::Pair, StageKind::Automaton, StageKind::Pair});
  stage_s_.assign(std::size_t(std::max(1, settings_.threads)) * wavefront_->stage_count(), 0.0);
  auto& a = model_.automata;
  const double face_over_area = model_.geometry().contact_length_m() / model_.geometry().area_m2();
  for (std::size_t i = 0; i < n; ++i) {
    const KernelMaterial& km = model_.materials[a.material[i]];
    a.shear_Pa[i] = km.shear_modulus_Pa;
    a.inv_shear_Pa[i] = km.inv_shear_modulus;
    a.mean_coupling[i] = km.mean_coupling;
    a.mean_factor[i] = km.mean_modulus_Pa * face_over_area;
    if (a.motion[i] & (kPrescribedX | kPrescribedY)) prescribed_.push_back(std::uint32_t(i));
  }
  grip_fx_.assign(prescribed_.size(), 0.0);
  grip_fy_.assign(prescribed_.size(), 0.0);
  // A step load (no ramp, or a program that starts at full speed): the prescribed components
  // move at λ(0)·v from t = 0. The kinetic energy that gives the grips is energy put in — it
  // enters the initial energy below — not energy the scheme created (docs/theory/integration.md
  // §4). With a ramp λ(0) = 0 and nothing changes.
  if (const double lf0 = load_factor(); lf0 != 0.0)
    for (const std::uint32_t i : prescribed_) {
      if (a.motion[i] & kPrescribedX) a.vx[i] = a.prescribed_vx[i] * lf0;
      if (a.motion[i] & kPrescribedY) a.vy[i] = a.prescribed_vy[i] * lf0;
    }
  refresh_tensors();
  energy_.initial = 0;
  update_energy();
  energy_.initial = energy_.kinetic + energy_.elastic;
}

Solver::~Solver() = default;

double Solver::load_factor() const {
  if (settings_.velocity_program) return settings_.velocity_program->factor(time_s_);
  const double T = settings_.load_ramp_time_s;
  if (T <= 0 || time_s_ >= T) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * time_s_ / T));
}

void Solver::refresh_tensors() {
  auto& a = model_.automata;
  const auto& p = model_.pairs;
  const double f = model_.geometry().contact_length_m() / model_.geometry().area_m2();
  const auto& r = *runs_;
  stages::averaged_stress(face_stress_view(a, p, r), r.face.data(), r.face.data() + r.face.size(),
                          f);
  fit_surface_stresses();
}

void Solver::checkpoint_state(StateStream& s) {
  // Not saved, because the next step overwrites it before reading it: the per-chunk moves and
  // breaks (written by the drift and bond stages), the rigid-body forces on automata (cleared for
  // the automata they touched, then recomputed), the bond stage's finish flags.
  s.io(time_s_);
  s.io(steps_);
  s.io(energy_);
  s.io(breaks_);
  s.io(phase_s_);
  s.io(ux_at_rebuild_);
  s.io(uy_at_rebuild_);
  s.io(contacts_dirty_);
  s.io(cylinder_travel_since_rebuild_);
  s.io(contact_slip_work_);
  s.io(grip_fx_);
  s.io(grip_fy_);
  // Loading: whatever the solver derives from the model's arrays during the run (a set rebuilt
  // when bonds break, say) must be rebuilt here from the loaded arrays, or saved above.
  const std::size_t n = model_.automaton_count();
  if (ux_at_rebuild_.size() != n || uy_at_rebuild_.size() != n ||
      grip_fx_.size() != prescribed_.size() || grip_fy_.size() != prescribed_.size())
    throw std::runtime_error("solver state of another model");
  // The patch-fit boundary set and its weights (boundary_stress.cpp): saved, not rebuilt, since
  // the weights come from the positions at the last break, not at the checkpoint.
  s.io(surface_automata_);
  s.io(deferred_pairs_);
  s.io(fit_begin_);
  s.io(fit_weights_);
  s.io(deferred_pair_);
  s.io(surface_flag_);
  s.io(initial_links_);
}

void Solver::run_steps(long count) {
  for (long k = 0; k < count; ++k) step();
}

void Solver::step() { (this->*kernel_)(); }

// --------------------------------------------------------------------------------- the step ----

template <class Flags>
void Solver::step_impl() {
  Model& m = model_;
  AutomatonArrays& a = m.automata;
  PairArrays& p = m.pairs;
  const std::vector<KernelMaterial>& mat = m.materials;
  const double dt = dt_, half_dt = 0.5 * dt_;
  const int threads = settings_.threads;
  const double S = m.geometry().contact_length_m();
  const double area = m.geometry().area_m2();
  const double face_over_area = S / area;
  const Effects& eff = settings_.effects;
  const double damp = eff.damping ? std::exp(-settings_.damping_per_s * half_dt) : 1.0;
  const double mu = eff.friction ? settings_.friction_coefficient : 0.0;
  const LatticeRuns& runs = *runs_;
  const auto chunk_automata = [&](std::size_t c) {
    return std::pair{chunk_begin_[c], chunk_begin_[c + 1]};
  };
  const auto chunk_pairs = [&](std::size_t c) {
    return std::pair{pair_chunk_begin_[c], pair_chunk_begin_[c + 1]};
  };
  const double lf_mid = [&] {
    const double t_old = time_s_;
    time_s_ += half_dt;
    const double v = load_factor();
    time_s_ = t_old;
    return v;
  }();

  // Neighbour lists are rebuilt when something moved more than half the skin since the last
  // build: the drift stage keeps the largest move of each chunk.
  ContactArrays& ct = m.contacts;
  const bool track_moves = eff.contact || !m.cylinders.empty();
  {
    PhaseTimer timer(phase_s_[int(Phase::Drift)]);
    double fastest_cylinder_move = 0;
    for (auto& c : m.cylinders) {
      c.centre_x_m += c.velocity_x_m_per_s * lf_mid * dt;
      c.centre_y_m += c.velocity_y_m_per_s * lf_mid * dt;
      const double move = std::hypot(c.velocity_x_m_per_s, c.velocity_y_m_per_s) * lf_mid * dt;
      c.travel_m += move;
      fastest_cylinder_move = std::max(fastest_cylinder_move, move);
    }
    cylinder_travel_since_rebuild_ += fastest_cylinder_move;
  }

  // Half kick of the translation with the forces in a.fx, a.fy (velocity Verlet, both halves of
  // the step); prescribed components take their ramped velocity lf·v_prescribed, and damping's
  // share of the kinetic energy is booked as damping work.
  const auto half_kick_translation = [&](std::size_t i, double lf) {
    const std::uint8_t mo = a.motion[i];
    double vx =
        (mo & kPrescribedX) ? a.prescribed_vx[i] * lf : a.vx[i] + half_dt * a.fx[i] * a.inv_mass[i];
    double vy =
        (mo & kPrescribedY) ? a.prescribed_vy[i] * lf : a.vy[i] + half_dt * a.fy[i] * a.inv_mass[i];
    if (eff.damping) {
      const double ke0 = vx * vx + vy * vy;
      if (!(mo & kPrescribedX)) vx *= damp;
      if (!(mo & kPrescribedY)) vy *= damp;
      a.damping_work[i] += 0.5 * a.mass[i] * (ke0 - vx * vx - vy * vy);
    }
    a.vx[i] = vx;
    a.vy[i] = vy;
  };

  // -- drift: half kick with last step's forces, then move --------------------------------------
  const auto stage_drift = [&](std::size_t chunk) {
    const auto [b, e] = chunk_automata(chunk);
    for (std::size_t i = b; i < e; ++i) {
      half_kick_translation(i, lf_mid);
      const double vx = a.vx[i], vy = a.vy[i];
      double w = 0;
      if constexpr (Flags::rotation)
        if (!(a.motion[i] & kFixedSpin)) w = a.omega[i] + half_dt * a.torque[i] * a.inv_inertia[i];
      a.omega[i] = w;
      a.dx_step[i] = vx * dt;
      a.dy_step[i] = vy * dt;
      a.ux[i] += a.dx_step[i];
      a.uy[i] += a.dy_step[i];
      if constexpr (Flags::rotation) {
        a.dtheta_step[i] = w * dt;
        a.theta[i] += a.dtheta_step[i];
      }
    }
    if (track_moves) {
      double max_move2 = 0;
      for (std::size_t i = b; i < e; ++i) {
        const double ex = a.ux[i] - ux_at_rebuild_[i], ey = a.uy[i] - uy_at_rebuild_[i];
        max_move2 = std::max(max_move2, ex * ex + ey * ey);
      }
      chunk_move2_[chunk] = max_move2;
    }
  };

  // -- pair kinematics: normal and shear relative displacements, predictor side strains --------
  const stages::MotionView motion_view{
      p.q_i.data(), p.q_j.data(),     a.ref_x.data(),   a.ref_y.data(),       a.ux.data(),
      a.uy.data(),  a.dx_step.data(), a.dy_step.data(), a.dtheta_step.data(), a.shear_Pa.data()};
  const stages::KinematicsView kinematics_view{motion_view, p.state.data(),  p.nx.data(),
                                               p.ny.data(), p.deps_i.data(), p.deps_j.data()};
  const auto stage_kinematics = [&](std::size_t chunk) {
    const auto [first, last] = runs.pair_runs(chunk);
    stages::pair_kinematics<Flags::rotation>(kinematics_view, first, last);
  };

  // -- mean-stress increments: Δσ_mean = K_eff·(S/Ω)·Σ q·Δε_side (docs/theory/mca-formulation.md
  // §4) -----
  const stages::MeanIncrementView mean_view{p.q_i.data(),         p.q_j.data(),
                                            p.deps_i.data(),      p.deps_j.data(),
                                            a.mean_factor.data(), a.mean_increment.data(),
                                            runs.zeros.data()};
  const auto stage_mean_stress = [&](std::size_t chunk) {
    const auto [first, last] = runs.face_runs(chunk);
    stages::mean_increment(mean_view, first, last);
  };

  // -- pair elastic update: final split with σ_ij = σ_ji, increments of σ and τ, new q ---------
  const stages::PairUpdateView update_view{
      motion_view,  p.state.data(), a.mean_coupling.data(), a.mean_increment.data(), p.sigma.data(),
      p.tau.data(), p.dl.data()};
  const auto stage_pair_update = [&](std::size_t chunk) {
    const auto [first, last] = runs.pair_runs(chunk);
    stages::pair_update<Flags::rotation>(update_view, first, last);
  };

  // -- automata: averaged stress, σ_zz, J2 return (Wilkins), ultimate strain --------------------
  const stages::FaceStressView stress_view = face_stress_view(a, p, runs);
  const auto stage_automata = [&](std::size_t chunk) {
    const auto [b, e] = chunk_automata(chunk);
    const auto [first, last] = runs.face_runs(chunk);
    stages::averaged_stress(stress_view, first, last, face_over_area);  // the elastic trial
    // Raw pointers: the return-map call would otherwise make GCC reload them per automaton.
    auto* const a_eq_plastic_strain = a.eq_plastic_strain.data();
    auto* const a_failed = a.failed.data();
    auto* const a_material = a.material.data();
    auto* const a_mean_increment = a.mean_increment.data();
    auto* const a_mean_stress = a.mean_stress.data();
    auto* const a_plastic_work = a.plastic_work.data();
    auto* const a_ret_centre = a.ret_centre.data();
    auto* const a_ret_centre_scale = a.ret_centre_scale.data();
    auto* const a_ret_dev_scale = a.ret_dev_scale.data();
    auto* const a_sxx = a.sxx.data();
    auto* const a_sxy = a.sxy.data();
    auto* const a_syy = a.syy.data();
    auto* const a_szz = a.szz.data();
    auto* const a_yielded = a.yielded.data();
    for (std::size_t i = b; i < e; ++i) {
      const KernelMaterial& mi = mat[a_material[i]];
      a_mean_stress[i] += a_mean_increment[i];
      if constexpr (Flags::plane_strain) a_szz[i] += mi.mean_coupling * a_mean_increment[i];
      mixture::PlaneStress3 t{a_sxx[i], a_syy[i], a_sxy[i], Flags::plane_strain ? a_szz[i] : 0.0};
      a_yielded[i] = 0;
      if constexpr (Flags::plastic) {
        if (mi.plastic && !a_failed[i] &&
            mixture::may_yield(t, a_eq_plastic_strain[i], mi.j2, !Flags::plane_strain)) {
          const mixture::ReturnMapResult r =
              Flags::plane_strain ? mixture::radial_return_3d(t, a_eq_plastic_strain[i], mi.j2)
                                  : mixture::plane_stress_return(t, a_eq_plastic_strain[i], mi.j2);
          if (r.yielded) {
            a_yielded[i] = 1;
            a_ret_centre[i] = r.centre;
            a_ret_centre_scale[i] = r.centre_scale;
            a_ret_dev_scale[i] = r.deviator_scale;
            t = mixture::apply_return(t, r, !Flags::plane_strain);
            if constexpr (Flags::plane_strain) {
              a_szz[i] = t.zz;
            } else {
              // The in-plane mean relaxes with the centre mode: the tracked σ_mean, a state of
              // the ledger's many-body energy only (the forces use its increments), relaxes by the
              // same factor. Subtracting the tensor's drop instead over-corrects where σ_mean is
              // not (2/3)·centre (missing faces, cylinder contacts) and let the stored energy grow
              // with each return (docs/theory/plastic-dissipation.md §3).
              a_mean_stress[i] *= r.centre_scale;
            }
            const double dep = r.plastic_strain_increment;
            a_eq_plastic_strain[i] += dep;
            // Dissipation of the step, Ω·σ:Δε_p with the returned stress; for both returns
            // σ:Δε_p = σ_int·Δε̄_p exactly, a product of two non-negative numbers, so the
            // per-automaton sum never decreases (docs/theory/plastic-dissipation.md §2).
            a_plastic_work[i] += area * r.final_intensity * dep;
            // End of the response function: the automaton loses its bonds — a fracture
            // effect: with fracture off it hardens on past ε_u (no bond ever breaks).
            if constexpr (Flags::fracture)
              if (a_eq_plastic_strain[i] + r.final_intensity / mi.youngs_modulus_Pa >=
                  mi.ultimate_strain)
                a_failed[i] = 1;
          }
        }
      }
      a_sxx[i] = t.xx;
      a_syy[i] = t.yy;
      a_sxy[i] = t.xy;
    }
  };

  // -- bond forces: plastic side corrections, Drucker–Prager breakage, unlinked contacts -------
  // The linked bonds in unit-stride runs (stages::linked_bond_forces); then, in pair order, the
  // few it flags: bonds that break now, and unlinked pairs (compression-only contact).
  const bool contact = eff.contact;
  const stages::BondForceView bond_view{a.yielded.data(),
                                        a.ret_centre.data(),
                                        a.ret_centre_scale.data(),
                                        a.ret_dev_scale.data(),
                                        a.inv_shear_Pa.data(),
                                        a.sxx.data(),
                                        a.syy.data(),
                                        a.sxy.data(),
                                        a.szz.data(),
                                        p.state.data(),
                                        p.q_i.data(),
                                        p.q_j.data(),
                                        p.nx.data(),
                                        p.ny.data(),
                                        p.strength_ratio.data(),
                                        p.compressive_strength_Pa.data(),
                                        p.sigma.data(),
                                        p.tau.data(),
                                        p.fx.data(),
                                        p.fy.data(),
                                        p.torque_i.data(),
                                        p.torque_j.data(),
                                        runs_->needs_finish.data(),
                                        deferred_pair_.data(),
                                        S};
  // A pair the bond kernel flagged (or a deferred bond that breaks after the sweep): the break
  // record, then the compression-only contact of unlinked pairs.
  const auto finish_pair = [&](std::size_t k, std::vector<BreakEvent>& events) {
    const std::uint32_t i = p.i[k], j = p.j[k];
    const KernelMaterial& mi = mat[a.material[i]];
    const KernelMaterial& mj = mat[a.material[j]];
    const double qi = p.q_i[k], qj = p.q_j[k];
    double sg = p.sigma[k], tu = p.tau[k];
    if (p.state[k] == std::uint8_t(PairState::Linked)) {
      // The bond breaks (Drucker–Prager at its contact point, docs/theory/fracture.md §1).
      BreakEvent ev;
      ev.time_s = time_s_ + dt;
      ev.pair = std::uint32_t(k);
      ev.i = i;
      ev.j = j;
      ev.type = p.type[k];
      ev.cause = BreakCause::DruckerPrager;
      ev.sigma_Pa = sg;
      ev.tau_Pa = tu;
      events.push_back(ev);
      p.state[k] = std::uint8_t(PairState::Unlinked);
      const double mc = harmonic(mi.contact_modulus_Pa, mj.contact_modulus_Pa);
      // Unstressed contact distance such that a compressed bond keeps its normal force.
      p.contact_gap_m[k] = (qi + qj) / (1.0 + std::min(sg, 0.0) / mc);
      // The pair update wrote the slip of unlinked pairs only.
      if (mu > 0) p.dl[k] = stages::step_slip<Flags::rotation>(motion_view, std::uint32_t(k), i, j);
    }
    sg = 0.0;
    tu = 0.0;
    if (contact) {
      // Compression only, from the geometry (the q's are frozen once unlinked).
      const double Dx = (a.ref_x[j] - a.ref_x[i]) + (a.ux[j] - a.ux[i]);
      const double Dy = (a.ref_y[j] - a.ref_y[i]) + (a.uy[j] - a.uy[i]);
      const double dist = std::sqrt(Dx * Dx + Dy * Dy);
      const double r0 = p.contact_gap_m[k];
      const double gap = dist - r0;
      if (gap < 0) {
        const double mc = harmonic(mi.contact_modulus_Pa, mj.contact_modulus_Pa);
        sg = mc * gap / r0;
        if (mu > 0) {
          const double g = harmonic(mi.shear_modulus_Pa, mj.shear_modulus_Pa);
          const double trial = p.tau[k] + 2.0 * g * p.dl[k] / r0;
          const double cap = mu * std::abs(sg);
          tu = std::clamp(trial, -cap, cap);
          // Slip work S·|τ|·|Δs|, Δs = (τ_trial − τ)·r0/(2g) the slip beyond the tangential
          // spring (docs/theory/plastic-dissipation.md §4).
          if (tu != trial)
            p.slip_work[k] += S * std::abs(tu) * std::abs(trial - tu) * r0 / (2.0 * g);
        }
      }
    }
    p.sigma[k] = sg;
    p.tau[k] = tu;
    const double nx = p.nx[k], ny = p.ny[k];
    p.fx[k] = S * (sg * nx - tu * ny);
    p.fy[k] = S * (sg * ny + tu * nx);
    if constexpr (Flags::rotation) {
      p.torque_i[k] = qi * S * tu;
      p.torque_j[k] = qj * S * tu;
    }
  };
  const auto stage_bond_forces = [&](std::size_t chunk) {
    const auto [first, last] = runs.pair_runs(chunk);
    stages::linked_bond_forces<Flags::plastic, Flags::fracture, Flags::rotation,
                               Flags::plane_strain>(bond_view, first, last);
    const auto [b, e] = chunk_pairs(chunk);
    auto& events = chunk_breaks_[chunk];
    events.clear();
    const std::uint8_t* const finish = runs.needs_finish.data();
    for (std::size_t k = b; k < e; ++k)
      if (finish[k]) finish_pair(k, events);
  };

  // -- the fused sweep: drift → kinematics → mean stress → pair update → automata → bond forces,
  // chunk by chunk (wavefront.hpp) -----------------------------------------------------------
  {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<WavefrontStage> stages{
        {stage_drift, StageKind::Automaton},       {stage_kinematics, StageKind::Pair},
        {stage_mean_stress, StageKind::Automaton}, {stage_pair_update, StageKind::Pair},
        {stage_automata, StageKind::Automaton},    {stage_bond_forces, StageKind::Pair}};
    std::fill(stage_s_.begin(), stage_s_.end(), 0.0);
    wavefront_->run(stages, chunk_count_, threads, stage_s_.data());
    // The stages interleave: their wall time is the sweep's, shared by the time spent in each.
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    constexpr Phase kStagePhase[] = {Phase::Drift,      Phase::Kinematics, Phase::MeanStress,
                                     Phase::PairUpdate, Phase::Automata,   Phase::BondForces};
    double busy = 0;
    for (double sec : stage_s_) busy += sec;
    for (std::size_t t = 0; t < stage_s_.size(); ++t)
      phase_s_[int(kStagePhase[t % 6])] += busy > 0 ? wall * stage_s_[t] / busy : 0.0;
  }
  // -- mca.boundary_stress = patch_fit: the surface automata's tensors, then the fracture test
  // of the bonds that touch them (serial, in pair order; docs/theory/boundary-stress.md §4) ----
  if (!surface_automata_.empty()) {
    PhaseTimer timer(phase_s_[int(Phase::Fracture)]);
    fit_surface_stresses();
    if constexpr (Flags::fracture) {
      auto& events = chunk_breaks_.back();
      for (const std::uint32_t k : deferred_pairs_) {
        if (p.state[k] != std::uint8_t(PairState::Linked)) continue;
        const std::uint32_t i = p.i[k], j = p.j[k];
        const double f = p.q_i[k] / (p.q_i[k] + p.q_j[k]);
        const mixture::PlaneStress3 c{
            a.sxx[i] + (a.sxx[j] - a.sxx[i]) * f, a.syy[i] + (a.syy[j] - a.syy[i]) * f,
            a.sxy[i] + (a.sxy[j] - a.sxy[i]) * f,
            Flags::plane_strain ? a.szz[i] + (a.szz[j] - a.szz[i]) * f : 0.0};
        if (mixture::drucker_prager_exceeded(c, p.strength_ratio[k], p.compressive_strength_Pa[k]))
          finish_pair(k, events);
      }
    }
  }
  // -- fracture bookkeeping (serial, few events, in pair order) --------------------------------
  if constexpr (Flags::fracture || Flags::plastic) {
    PhaseTimer timer(phase_s_[int(Phase::Fracture)]);
    const std::size_t first_new = breaks_.size();
    for (const auto& cb : chunk_breaks_) breaks_.insert(breaks_.end(), cb.begin(), cb.end());
    // In (i, j) order, whatever the pair storage order: two breaks at one automaton in one step
    // update its σ_mean in this order.
    std::sort(breaks_.begin() + std::ptrdiff_t(first_new), breaks_.end(),
              [](const BreakEvent& x, const BreakEvent& y) {
                return x.i != y.i ? x.i < y.i : x.j < y.j;
              });
    if constexpr (Flags::plastic && Flags::fracture) fail_automata_beyond_ultimate_strain();
    if (breaks_.size() > first_new) {
      apply_breaks(first_new);
      update_surface_set();
    }
  }

  // -- contacts between automata that were never lattice neighbours ----------------------------
  // Neighbour lists (cell-list contacts, rigid-body candidates) are rebuilt only when something
  // moved more than half the skin since the last build, or bonds broke.
  const bool automaton_contacts = eff.contact && !breaks_.empty();
  if (automaton_contacts || !m.cylinders.empty()) {
    PhaseTimer timer(phase_s_[int(Phase::Contacts)]);
    const double max_move2 = *std::max_element(chunk_move2_.begin(), chunk_move2_.end());
    const double half_skin = 0.5 * settings_.contact_skin * m.geometry().size_m;
    if (contacts_dirty_ || max_move2 > half_skin * half_skin ||
        cylinder_travel_since_rebuild_ > half_skin)
      rebuild_contacts();
  }
  if (automaton_contacts) {
    PhaseTimer timer(phase_s_[int(Phase::Contacts)]);
    const double d = m.geometry().size_m;
    for (std::size_t c = 0; c < ct.size(); ++c) {
      const std::uint32_t i = ct.i[c], j = ct.j[c];
      const double Dx = (a.ref_x[j] - a.ref_x[i]) + (a.ux[j] - a.ux[i]);
      const double Dy = (a.ref_y[j] - a.ref_y[i]) + (a.uy[j] - a.uy[i]);
      const double dist = std::sqrt(Dx * Dx + Dy * Dy);
      ct.fx[c] = ct.fy[c] = ct.torque[c] = ct.energy[c] = 0.0;
      if (dist >= d) {
        ct.tau[c] = 0.0;
        continue;
      }
      const KernelMaterial& mi = mat[a.material[i]];
      const KernelMaterial& mj = mat[a.material[j]];
      const double mc = harmonic(mi.contact_modulus_Pa, mj.contact_modulus_Pa);
      const double nx = Dx / dist, ny = Dy / dist;
      const double sg = mc * (dist - d) / d;
      double tu = 0;
      if (mu > 0) {
        double dl = -(a.dx_step[j] - a.dx_step[i]) * ny + (a.dy_step[j] - a.dy_step[i]) * nx;
        if constexpr (Flags::rotation) dl -= 0.5 * dist * (a.dtheta_step[i] + a.dtheta_step[j]);
        const double g = harmonic(mi.shear_modulus_Pa, mj.shear_modulus_Pa);
        const double trial = ct.tau[c] + 2.0 * g * dl / d;
        tu = std::clamp(trial, -mu * std::abs(sg), mu * std::abs(sg));
        // Slip work and the tangential spring's energy (docs/theory/plastic-dissipation.md §4).
        if (tu != trial)
          contact_slip_work_ += S * std::abs(tu) * std::abs(trial - tu) * d / (2.0 * g);
        ct.energy[c] = S * d * tu * tu / (4.0 * g);
      }
      ct.tau[c] = tu;
      ct.fx[c] = S * (sg * nx - tu * ny);
      ct.fy[c] = S * (sg * ny + tu * nx);
      ct.torque[c] = 0.5 * dist * S * tu;
      ct.energy[c] += 0.5 * S * d * sg * sg / mc;
    }
  }

  // -- rigid cylinders: contact with the automata near them (docs/theory/load-points.md) -------
  if (!m.cylinders.empty()) {
    PhaseTimer timer(phase_s_[int(Phase::RigidBodies)]);
    const double half = 0.5 * m.geometry().size_m;
    // Only the automata touched last step carry a force to clear.
    for (const std::uint32_t i : ext_touched_) ext_fx_[i] = ext_fy_[i] = ext_torque_[i] = 0.0;
    ext_touched_.clear();
    for (auto& cyl : m.cylinders) {
      const double old_fx = cyl.force_x_N_per_m, old_fy = cyl.force_y_N_per_m;
      cyl.force_x_N_per_m = cyl.force_y_N_per_m = cyl.contact_energy_J_per_m = 0.0;
      cyl.contacts = 0;
      const double cvx = cyl.velocity_x_m_per_s * lf_mid, cvy = cyl.velocity_y_m_per_s * lf_mid;
      const bool pad = cyl.law == CylinderContactLaw::WinklerPad;
      const bool patch = cyl.law == CylinderContactLaw::LoadPatch;
      if (patch) push_with_load_patch(cyl, a, half, ext_fx_, ext_fy_, ext_touched_);
      for (std::size_t c = 0; c < cyl.candidates.size() && !patch; ++c) {
        const std::uint32_t i = cyl.candidates[c];
        const double X = a.ref_x[i] + a.ux[i] - cyl.centre_x_m;
        const double Y = a.ref_y[i] + a.uy[i] - cyl.centre_y_m;
        const double dist = std::sqrt(X * X + Y * Y);
        const double overlap = cyl.radius_m + half - dist;
        if (overlap <= 0) {
          cyl.candidate_tau[c] = 0.0;
          continue;
        }
        ++cyl.contacts;
        const KernelMaterial& mi = mat[a.material[i]];
        double fn, k_t, stored;
        if (pad) {
          // The pad on the automaton's face (load-points.md §4): C1 in the penetration.
          const PadFaceResponse r = pad_face_response(overlap, cyl.face_length_m, cyl.radius_m,
                                                      cyl.pad_stiffness_Pa_per_m);
          fn = r.force_N_per_m;
          k_t = r.stiffness_Pa;  // the pad as stiff in shear as in compression (friction only)
          stored = r.energy_J_per_m;
        } else {
          // Face of the automaton compressed over its half size: σ = M·δ/(d/2), F = σ·S.
          const double k_n = mi.contact_modulus_Pa * S / half;
          fn = k_n * overlap;
          k_t = mi.shear_modulus_Pa * S / half;
          stored = 0.5 * fn * overlap;
        }
        const double nx = X / dist, ny = Y / dist;  // from the cylinder to the automaton
        double ft = 0;
        if (mu > 0) {
          const double vt = -(a.vx[i] - cvx) * ny + (a.vy[i] - cvy) * nx - a.omega[i] * half;
          ft = std::clamp(cyl.candidate_tau[c] - k_t * vt * dt, -mu * fn, mu * fn);
          cyl.candidate_tau[c] = ft;
        }
        const double fx = fn * nx - ft * ny, fy = fn * ny + ft * nx;
        ext_touched_.push_back(i);
        ext_fx_[i] += fx;
        ext_fy_[i] += fy;
        if constexpr (Flags::rotation) ext_torque_[i] += -half * ft;
        cyl.force_x_N_per_m -= fx;
        cyl.force_y_N_per_m -= fy;
        cyl.contact_energy_J_per_m += stored;
      }
      // Work the cylinder did on the automata over this step (trapezoid in the force).
      energy_.external_work -=
          0.5 * ((old_fx + cyl.force_x_N_per_m) * cvx + (old_fy + cyl.force_y_N_per_m) * cvy) * dt;
    }
    // In id order, once each (two cylinders may touch one automaton).
    std::sort(ext_touched_.begin(), ext_touched_.end());
    ext_touched_.erase(std::unique(ext_touched_.begin(), ext_touched_.end()), ext_touched_.end());
  }

  // -- gather and kick: each automaton sums its pairs' forces in slot order, then the second half
  // kick with the new forces -------------------------------------------------------------------
  time_s_ += dt;
  ++steps_;
  const double lf_new = load_factor();
  {
    PhaseTimer timer(phase_s_[int(Phase::GatherKick)]);
    const stages::GatherView gather_view{p.fx.data(),       p.fy.data(),      p.torque_i.data(),
                                         p.torque_j.data(), a.fx.data(),      a.fy.data(),
                                         a.torque.data(),   runs.zeros.data()};
    parallel_chunks(chunk_count_, threads, [&](std::size_t chunk) {
      const auto [b, e] = chunk_automata(chunk);
      const auto [first, last] = runs.face_runs(chunk);
      stages::gather_forces<Flags::rotation>(gather_view, first, last);
      double* afx = a.fx.data();
      double* afy = a.fy.data();
      double* atq = a.torque.data();
      // Rigid-body forces on the automata of this block that a cylinder touches.
      for (auto it = std::lower_bound(ext_touched_.begin(), ext_touched_.end(), std::uint32_t(b));
           it != ext_touched_.end() && *it < e; ++it) {
        afx[*it] += ext_fx_[*it];
        afy[*it] += ext_fy_[*it];
        atq[*it] += ext_torque_[*it];
      }
      if (!ct.slot_begin.empty())
        for (std::size_t i = b; i < e; ++i)
          for (std::uint32_t s = ct.slot_begin[i]; s < ct.slot_begin[i + 1]; ++s) {
            const std::uint32_t entry = ct.slots[s], c = entry & kSlotIndexMask;
            const double sign = (entry & kSlotIsJ) ? -1.0 : 1.0;
            afx[i] += sign * ct.fx[c];
            afy[i] += sign * ct.fy[c];
            if constexpr (Flags::rotation) atq[i] += ct.torque[c];
          }
      for (std::size_t i = b; i < e; ++i) {
        half_kick_translation(i, lf_new);
        if constexpr (Flags::rotation)
          if (!(a.motion[i] & kFixedSpin)) a.omega[i] += half_dt * atq[i] * a.inv_inertia[i];
      }
    });
  }

  // -- grips take the reaction ----------------------------------------------------------------
  {
    PhaseTimer timer(phase_s_[int(Phase::Grips)]);
    // Grip work: the grip force is what keeps a prescribed component on its velocity,
    // F_grip = m·Δv/Δt − F_internal; work F_grip·Δx (trapezoid over the step).
    for (std::size_t g = 0; g < prescribed_.size(); ++g) {
      const std::uint32_t i = prescribed_[g];
      const std::uint8_t mo = a.motion[i];
      double fx = 0, fy = 0;
      if (mo & kPrescribedX)
        fx = a.mass[i] * a.prescribed_vx[i] * (lf_new - lf_mid) / half_dt - a.fx[i];
      if (mo & kPrescribedY)
        fy = a.mass[i] * a.prescribed_vy[i] * (lf_new - lf_mid) / half_dt - a.fy[i];
      energy_.external_work +=
          0.5 * ((grip_fx_[g] + fx) * a.dx_step[i] * ((mo & kPrescribedX) ? 1 : 0) +
                 (grip_fy_[g] + fy) * a.dy_step[i] * ((mo & kPrescribedY) ? 1 : 0));
      grip_fx_[g] = fx;
      grip_fy_[g] = fy;
    }
  }
}

// ------------------------------------------------------------------------- fracture helpers ----

void Solver::fail_automata_beyond_ultimate_strain() {
  AutomatonArrays& a = model_.automata;
  PairArrays& p = model_.pairs;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.failed[i] != 1) continue;
    a.failed[i] = 2;  // handled
    for (std::uint32_t s = a.slot_begin[i]; s < a.slot_begin[i + 1]; ++s) {
      const std::uint32_t k = a.slots[s] & kSlotIndexMask;
      if (p.state[k] != std::uint8_t(PairState::Linked)) continue;
      BreakEvent ev;
      ev.time_s = time_s_ + dt_;
      ev.pair = k;
      ev.i = p.i[k];
      ev.j = p.j[k];
      ev.type = p.type[k];
      ev.cause = BreakCause::UltimateStrain;
      ev.failed_automaton = std::uint32_t(i);
      ev.sigma_Pa = p.sigma[k];
      ev.tau_Pa = p.tau[k];
      breaks_.push_back(ev);
      p.state[k] = std::uint8_t(PairState::Unlinked);
      const KernelMaterial& mi = model_.materials[a.material[p.i[k]]];
      const KernelMaterial& mj = model_.materials[a.material[p.j[k]]];
      const double mc = harmonic(mi.contact_modulus_Pa, mj.contact_modulus_Pa);
      p.contact_gap_m[k] = (p.q_i[k] + p.q_j[k]) / (1.0 + std::min(p.sigma[k], 0.0) / mc);
      p.sigma[k] = p.tau[k] = 0.0;
      p.fx[k] = p.fy[k] = p.torque_i[k] = p.torque_j[k] = 0.0;
    }
  }
}

void Solver::update_surface_set() {
  surface_automata_.clear();
  deferred_pairs_.clear();
  fit_weights_.clear();
  fit_begin_.assign(1, 0);
  const auto& a = model_.automata;
  const auto& p = model_.pairs;
  deferred_pair_.assign(p.size(), 0);
  if (settings_.boundary_stress != BoundaryStress::PatchFit) return;
  // Fitted: the automata on the specimen's own boundaries (edges, pores), as long as they keep
  // all their bonds. An automaton that lost a bond lies on a crack face or at a crack tip, where
  // the field is not smooth over the patch (the tip's concentration is the load the next bond
  // carries) and a linear fit would smooth it away: it keeps its face-corrected tensor
  // (docs/theory/boundary-stress.md §4).
  const std::size_t n = a.size();
  const bool first = initial_links_.empty();
  if (first) initial_links_.resize(n);
  surface_flag_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t links = 0;
    for (std::uint32_t s = a.slot_begin[i]; s < a.slot_begin[i + 1]; ++s)
      links += p.state[a.slots[s] & kSlotIndexMask] == std::uint8_t(PairState::Linked);
    if (first) initial_links_[i] = links;
    surface_flag_[i] = links < 6;
    if (links < 6 && links == initial_links_[i]) {
      surface_automata_.push_back(std::uint32_t(i));
      for (std::uint32_t s = a.slot_begin[i]; s < a.slot_begin[i + 1]; ++s)
        deferred_pair_[a.slots[s] & kSlotIndexMask] = 1;
    }
  }
  for (std::size_t k = 0; k < p.size(); ++k)
    if (deferred_pair_[k] && p.state[k] == std::uint8_t(PairState::Linked))
      deferred_pairs_.push_back(std::uint32_t(k));
    else
      deferred_pair_[k] = 0;
  // The weights from the current geometry: rebuilt with the set (when bonds break), so they
  // follow the specimen's shape; between rebuilds the positions change by the small strains only.
  for (const std::uint32_t i : surface_automata_) {
    patch_fit_weights(a, p, i, surface_flag_.data(), fit_weights_);
    fit_begin_.push_back(std::uint32_t(fit_weights_.size()));
  }
}

void Solver::fit_surface_stresses() {
  auto& a = model_.automata;
  for (std::size_t n = 0; n < surface_automata_.size(); ++n) {
    if (fit_begin_[n] == fit_begin_[n + 1]) continue;  // undefined: the face-corrected tensor
    const std::uint32_t i = surface_automata_[n];
    const InPlaneStress s = apply_patch_fit(a, fit_weights_.data() + fit_begin_[n],
                                            fit_weights_.data() + fit_begin_[n + 1]);
    a.sxx[i] = s.xx;
    a.syy[i] = s.yy;
    a.sxy[i] = s.xy;
  }
}

void Solver::apply_breaks(std::size_t first_new) {
  AutomatonArrays& a = model_.automata;
  const PairArrays& p = model_.pairs;
  const double S = model_.geometry().contact_length_m(), area = model_.geometry().area_m2();
  for (std::size_t e = first_new; e < breaks_.size(); ++e) {
    BreakEvent& ev = breaks_[e];
    const std::uint32_t k = ev.pair;
    const double qi = p.q_i[k], qj = p.q_j[k];
    ev.x_m = a.ref_x[ev.i] + a.ux[ev.i] + p.nx[k] * qi;
    ev.y_m = a.ref_y[ev.i] + a.uy[ev.i] + p.ny[k] * qi;
    const KernelMaterial& mi = model_.materials[a.material[ev.i]];
    const KernelMaterial& mj = model_.materials[a.material[ev.j]];
    // The bond's share of the potential is lost to the crack, and the broken face no longer adds
    // volumetric strain to either automaton's σ_mean (its stiffness-split side elongation leaves).
    const PairElasticState st = pair_elastic_state(mi, mj, qi, qj, ev.sigma_Pa, ev.tau_Pa,
                                                   a.mean_stress[ev.i], a.mean_stress[ev.j], S);
    const double Q = qi * mj.shear_modulus_Pa + qj * mi.shear_modulus_Pa;
    // The volumetric energy change of the reset is not a loss of the crack: it stays in the
    // ledger's elastic term (and in the balance residual, which shows how far the reset is from
    // the energy of a free surface).
    for (const auto& [id, km, side_elongation] :
         {std::tuple{ev.i, &mi, st.elongation_m * mj.shear_modulus_Pa / Q * qi},
          std::tuple{ev.j, &mj, st.elongation_m * mi.shear_modulus_Pa / Q * qj}}) {
      a.mean_stress[id] -= km->mean_modulus_Pa * (S / area) * side_elongation;
      a.broken_bonds[id]++;
    }
    energy_.fracture += st.energy_J_per_m;
  }
  contacts_dirty_ = true;
}

void Solver::rebuild_contacts() {
  Model& m = model_;
  AutomatonArrays& a = m.automata;
  const PairArrays& p = m.pairs;
  const std::size_t n = a.size();
  const double d = m.geometry().size_m;
  const double reach = d * (1.0 + settings_.contact_skin);
  // Rigid-body candidates: automata that can touch a cylinder before the next rebuild.
  for (auto& cyl : m.cylinders) {
    const double lim = cyl.radius_m + 0.5 * d + settings_.contact_skin * d;
    std::vector<std::uint32_t> cand;
    std::vector<double> tau;
    std::size_t old = 0;
    // A cylinder with a surface list touches only those automata (in id order, as the list); a
    // load patch those of them within its half-width (plus the skin) along its tangent.
    const bool listed = !cyl.surface.empty();
    const bool patch = cyl.law == CylinderContactLaw::LoadPatch;
    const double reach_t = cyl.patch_half_width_m + settings_.contact_skin * d;
    const std::size_t count = listed ? cyl.surface.size() : n;
    for (std::size_t s = 0; s < count; ++s) {
      const std::size_t i = listed ? cyl.surface[s] : s;
      const double X = a.ref_x[i] + a.ux[i] - cyl.centre_x_m,
                   Y = a.ref_y[i] + a.uy[i] - cyl.centre_y_m;
      if (patch ? std::abs(-cyl.inward_y * X + cyl.inward_x * Y) > reach_t
                : X * X + Y * Y > lim * lim)
        continue;
      while (old < cyl.candidates.size() && cyl.candidates[old] < i) ++old;
      cand.push_back(std::uint32_t(i));
      tau.push_back(old < cyl.candidates.size() && cyl.candidates[old] == i ? cyl.candidate_tau[old]
                                                                            : 0.0);
    }
    cyl.candidates = std::move(cand);
    cyl.candidate_tau = std::move(tau);
  }
  cylinder_travel_since_rebuild_ = 0;
  // Automaton–automaton contacts only matter once something has broken.
  if (!breaks_.empty() && settings_.effects.contact) {
    double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = a.ref_x[i] + a.ux[i], y = a.ref_y[i] + a.uy[i];
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
    const int cx = std::max(1, int((xmax - xmin) / reach) + 1);
    const int cy = std::max(1, int((ymax - ymin) / reach) + 1);
    std::vector<std::uint32_t> head(std::size_t(cx) * cy + 1, 0), next(n);
    std::vector<std::uint32_t> cell_of(n);
    for (std::size_t i = 0; i < n; ++i) {
      const int ix = std::min(cx - 1, int((a.ref_x[i] + a.ux[i] - xmin) / reach));
      const int iy = std::min(cy - 1, int((a.ref_y[i] + a.uy[i] - ymin) / reach));
      cell_of[i] = std::uint32_t(iy * cx + ix);
      head[cell_of[i] + 1]++;
    }
    for (std::size_t c = 0; c + 1 < head.size(); ++c) head[c + 1] += head[c];
    std::vector<std::uint32_t> fill(head.begin(), head.end() - 1);
    for (std::size_t i = 0; i < n; ++i) next[fill[cell_of[i]]++] = std::uint32_t(i);
    ContactArrays fresh;
    const ContactArrays& old = m.contacts;
    std::size_t o = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double xi = a.ref_x[i] + a.ux[i], yi = a.ref_y[i] + a.uy[i];
      const int ix = int(cell_of[i] % std::uint32_t(cx)), iy = int(cell_of[i] / std::uint32_t(cx));
      std::vector<std::uint32_t> found;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int jx = ix + dx, jy = iy + dy;
          if (jx < 0 || jy < 0 || jx >= cx || jy >= cy) continue;
          const std::size_t cell = std::size_t(jy) * cx + jx;
          for (std::uint32_t s = head[cell]; s < head[cell + 1]; ++s) {
            const std::uint32_t j = next[s];
            if (j <= i) continue;
            const double ex = a.ref_x[j] + a.ux[j] - xi, ey = a.ref_y[j] + a.uy[j] - yi;
            if (ex * ex + ey * ey < reach * reach) found.push_back(j);
          }
        }
      std::sort(found.begin(), found.end());
      for (std::uint32_t j : found) {
        bool lattice = false;  // lattice neighbours interact through their pair, linked or not
        for (std::uint32_t s = a.slot_begin[i]; s < a.slot_begin[i + 1] && !lattice; ++s) {
          const std::uint32_t k = a.slots[s] & kSlotIndexMask;
          lattice = (p.i[k] == j || p.j[k] == j);
        }
        if (lattice) continue;
        while (o < old.size() && (old.i[o] < i || (old.i[o] == i && old.j[o] < j))) ++o;
        fresh.i.push_back(std::uint32_t(i));
        fresh.j.push_back(j);
        fresh.tau.push_back(o < old.size() && old.i[o] == i && old.j[o] == j ? old.tau[o] : 0.0);
      }
    }
    const std::size_t nc = fresh.size();
    fresh.fx.assign(nc, 0.0);
    fresh.fy.assign(nc, 0.0);
    fresh.torque.assign(nc, 0.0);
    fresh.energy.assign(nc, 0.0);
    fresh.slot_begin.assign(n + 1, 0);
    for (std::size_t c = 0; c < nc; ++c) {
      fresh.slot_begin[fresh.i[c] + 1]++;
      fresh.slot_begin[fresh.j[c] + 1]++;
    }
    for (std::size_t i = 0; i < n; ++i) fresh.slot_begin[i + 1] += fresh.slot_begin[i];
    fresh.slots.assign(fresh.slot_begin[n], 0);
    std::vector<std::uint32_t> pos(fresh.slot_begin.begin(), fresh.slot_begin.end() - 1);
    for (std::size_t c = 0; c < nc; ++c) {
      fresh.slots[pos[fresh.i[c]]++] = std::uint32_t(c);
      fresh.slots[pos[fresh.j[c]]++] = std::uint32_t(c) | kSlotIsJ;
    }
    m.contacts = std::move(fresh);
  }
  std::copy(a.ux.begin(), a.ux.end(), ux_at_rebuild_.begin());
  std::copy(a.uy.begin(), a.uy.end(), uy_at_rebuild_.begin());
  contacts_dirty_ = false;
}

// ----------------------------------------------------------------------------- observations ----

const EnergyLedger& Solver::update_energy() {
  const Model& m = model_;
  const AutomatonArrays& a = m.automata;
  const PairArrays& p = m.pairs;
  const double S = m.geometry().contact_length_m(), area = m.geometry().area_m2();
  const double jpm = m.geometry().inertia_per_mass_m2();
  double kinetic = 0, elastic = 0, plastic = 0, damping = 0, friction = contact_slip_work_;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const KernelMaterial& km = m.materials[a.material[i]];
    kinetic +=
        0.5 * a.mass[i] * (a.vx[i] * a.vx[i] + a.vy[i] * a.vy[i] + jpm * a.omega[i] * a.omega[i]);
    elastic += volumetric_energy(km, a.mean_stress[i], area);
    plastic += a.plastic_work[i];
    damping += a.damping_work[i];
  }
  // Pairs in (i, j) order (each automaton's slots where it is the pair's i, in the CSR order of
  // the other's id): the sums do not depend on the pair storage order.
  for (std::size_t id = 0; id < a.size(); ++id)
    for (std::uint32_t sl = a.slot_begin[id]; sl < a.slot_begin[id + 1]; ++sl) {
      if (a.slots[sl] & kSlotIsJ) continue;
      const std::uint32_t k = a.slots[sl];
      friction += p.slip_work[k];
      const std::uint32_t i = p.i[k], j = p.j[k];
      const KernelMaterial& mi = m.materials[a.material[i]];
      const KernelMaterial& mj = m.materials[a.material[j]];
      if (p.state[k] == std::uint8_t(PairState::Linked)) {
        elastic += pair_elastic_state(mi, mj, p.q_i[k], p.q_j[k], p.sigma[k], p.tau[k],
                                      a.mean_stress[i], a.mean_stress[j], S)
                       .energy_J_per_m;
      } else if (p.sigma[k] != 0.0) {
        const double mc = harmonic(mi.contact_modulus_Pa, mj.contact_modulus_Pa);
        elastic += 0.5 * S * p.contact_gap_m[k] * p.sigma[k] * p.sigma[k] / mc;
        // The tangential spring of a frictional contact, S·r0·τ²/(4g) (Δτ = 2g·Δl/r0).
        if (p.tau[k] != 0.0)
          elastic += S * p.contact_gap_m[k] * p.tau[k] * p.tau[k] /
                     (4.0 * harmonic(mi.shear_modulus_Pa, mj.shear_modulus_Pa));
      }
    }
  for (double e : m.contacts.energy) elastic += e;
  for (const auto& c : m.cylinders) elastic += c.contact_energy_J_per_m;
  energy_.kinetic = kinetic;
  energy_.elastic = elastic;
  energy_.plastic = plastic;
  energy_.damping = damping;
  energy_.friction = friction;
  if (!std::isfinite(kinetic) || !std::isfinite(elastic)) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "NaN or infinite energy at step %ld (t = %.6g s)", steps_,
                  time_s_);
    throw io::NumericalError(buf);
  }
  const double input = std::max(0.0, energy_.initial + energy_.external_work);
  if (steps_ > 0 && kinetic + elastic > settings_.energy_blowup_factor * input + 1e-20) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "energy blow-up at step %ld (t = %.6g s): kinetic + elastic = %.4g J/m exceeds "
                  "%.2f x the energy put in (%.4g J/m); the time step is likely too large "
                  "(mca.time_step_safety = %.3g)",
                  steps_, time_s_, kinetic + elastic, settings_.energy_blowup_factor, input,
                  settings_.time_step_safety);
    throw io::NumericalError(buf);
  }
  return energy_;
}

std::array<long, 4> Solver::broken_by_type() const {
  std::array<long, 4> counts{0, 0, 0, 0};
  for (const auto& e : breaks_) counts[std::min<int>(e.type, 3)]++;
  return counts;
}

std::array<double, 2> Solver::group_reaction(int group) const {
  std::array<double, 2> f{0, 0};
  const auto& a = model_.automata;
  for (std::size_t g = 0; g < prescribed_.size(); ++g) {
    if (a.group[prescribed_[g]] != group) continue;
    f[0] += grip_fx_[g];
    f[1] += grip_fy_[g];
  }
  return f;
}

std::string Solver::timing_report() const {
  std::ostringstream os;
  double total = 0;
  for (double s : phase_s_) total += s;
  os << "phase timers (" << steps_ << " steps, " << model_.automaton_count() << " automata):\n";
  for (int k = 0; k < int(Phase::Count); ++k) {
    if (phase_s_[k] <= 0) continue;
    char buf[128];
    std::snprintf(buf, sizeof buf, "  %-12s %9.3f s  %5.1f %%\n", to_string(Phase(k)), phase_s_[k],
                  total > 0 ? 100.0 * phase_s_[k] / total : 0.0);
    os << buf;
  }
  if (steps_ > 0 && total > 0) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "  throughput   %.3g automaton-steps/s\n",
                  double(steps_) * double(model_.automaton_count()) / total);
    os << buf;
  }
  return os.str();
}

}  // namespace cermet::mca
