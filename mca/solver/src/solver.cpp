// The MCA time step. Formulation: docs/theory/mca-formulation.md, after Psakhie, Shilko, Smolin et
// al., "Movable cellular automata method", Frattura ed Integrità Strutturale 24 (2013) 26–59 and
// Comput. Mech. (2015), with the corrections docs/theory/mca-formulation.md records (D = 3ν/(1+ν);
// σ_mean increments from the current step's side strains, option (b) — the lagged form is
// unconditionally unstable).
#include "cermet/mca/solver.hpp"
#include "cermet/mca/stability.hpp"
#include "cermet/mca/state_stream.hpp"
#include "cermet/mca/wavefront.hpp"
#include "stages/automaton_update.hpp"
#include "stages/contacts.hpp"
#include "stages/cylinders.hpp"
#include "stages/integration.hpp"
#include "stages/lattice_kernels.hpp"
#include "stages/neighbour_lists.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cermet/io/errors.hpp"
#include "cermet/mixture/j2_return.hpp"
#include "cermet/mixture/pair_strength.hpp"
#include "cermet/mixture/stress_measures.hpp"

namespace cermet::mca {

const char* to_string(StepStage p) {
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

class StageTimer {
 public:
  explicit StageTimer(double& slot) : slot_(slot), start_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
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

/// The linked bonds' view of the state (stages::linked_bond_forces).
stages::BondForceView bond_force_view(const AutomatonArrays& a, PairArrays& p, LatticeRuns& runs,
                                      const std::uint8_t* deferred_fracture, double S) {
  return {a.yielded.data(),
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
          p.compression_tension_ratio.data(),
          p.compressive_strength_Pa.data(),
          p.sigma.data(),
          p.tau.data(),
          p.fx.data(),
          p.fy.data(),
          p.torque_i.data(),
          p.torque_j.data(),
          runs.needs_finish.data(),
          deferred_fracture,
          S};
}

/// The pairs' forces and the automata's sums (stages::gather_forces).
stages::GatherView gather_view_of(AutomatonArrays& a, const PairArrays& p,
                                  const LatticeRuns& runs) {
  return {p.fx.data(), p.fy.data(), p.torque_i.data(), p.torque_j.data(),
          a.fx.data(), a.fy.data(), a.torque.data(),   runs.zeros.data()};
}

/// The averaged-stress view of the state (stages::averaged_stress).
stages::FaceStressView face_stress_view(AutomatonArrays& a, const PairArrays& p,
                                        const LatticeRuns& runs) {
  return {p.state.data(), p.q_i.data(),   p.q_j.data(),      p.nx.data(),
          p.ny.data(),    p.sigma.data(), p.tau.data(),      a.sxx.data(),
          a.syy.data(),   a.sxy.data(),   runs.zeros.data(), runs.zero_states.data()};
}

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

}  // namespace

// ------------------------------------------------------------------------------- construction --

Solver::Solver(Model& model, const SolverSettings& settings) : model_(model), settings_(settings) {
  set_time_step();
  select_kernel();
  const std::size_t n = model_.automaton_count();
  ext_fx_.assign(n, 0.0);
  ext_fy_.assign(n, 0.0);
  ext_torque_.assign(n, 0.0);
  ux_at_rebuild_.assign(n, 0.0);
  uy_at_rebuild_.assign(n, 0.0);
  build_sweep();
  chunk_breaks_.resize(chunk_count_);
  chunk_move2_.assign(chunk_count_, 0.0);
  update_surface_set();
  cache_automaton_constants();
  // A step load (no ramp, or a program that starts at full speed): the prescribed components
  // move at λ(0)·v from t = 0. The kinetic energy that gives the grips is energy put in — it
  // enters the initial energy below — not energy the scheme created (docs/theory/integration.md
  // §4). With a ramp λ(0) = 0 and nothing changes.
  auto& a = model_.automata;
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

void Solver::set_time_step() {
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
}

void Solver::select_kernel() {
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
}

void Solver::build_sweep() {
  const std::size_t n = model_.automaton_count();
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
  wavefront_ = std::make_unique<Wavefront>(std::vector<StageKind>{
      StageKind::Automaton, StageKind::Pair, StageKind::Automaton, StageKind::Pair,
      StageKind::Automaton, StageKind::Pair, StageKind::Automaton});
  regather_chunk_.assign(chunk_count_, 0);
  sweep_stage_s_.assign(std::size_t(std::max(1, settings_.threads)) * wavefront_->stage_count(),
                        0.0);
}

void Solver::cache_automaton_constants() {
  const std::size_t n = model_.automaton_count();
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
}

Solver::~Solver() = default;

double Solver::load_factor() const { return load_factor_at(time_s_); }

double Solver::load_factor_at(double t_s) const {
  if (settings_.velocity_program) return settings_.velocity_program->factor(t_s);
  const double T = settings_.load_ramp_time_s;
  if (T <= 0 || t_s >= T) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * t_s / T));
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
  s.io(stage_time_s_);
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
// The stages in step order (solver.hpp), each timed; the stage functions are in stages/.

template <class Flags>
void Solver::step_impl() {
  const double lf_mid = load_factor_at(time_s_ + 0.5 * dt_);
  const stages::StepClock clock = step_clock();  // both half kicks of the step
  {
    StageTimer timer(stage_time_s_[int(StepStage::Drift)]);
    cylinder_travel_since_rebuild_ += stages::move_cylinders(model_.cylinders, lf_mid, dt_);
  }
  // drift → kinematics → mean stress → pair update → automata → bond forces, fused.
  fused_sweep<Flags>(lf_mid, clock);
  // mca.boundary_stress = patch_fit: the surface automata's tensors, then the fracture test of
  // the bonds that touch them (docs/theory/boundary-stress.md §4).
  if (!surface_automata_.empty()) {
    StageTimer timer(stage_time_s_[int(StepStage::Fracture)]);
    fit_surface_stresses();
    if constexpr (Flags::fracture) test_deferred_bonds<Flags::rotation, Flags::plane_strain>();
  }
  if constexpr (Flags::fracture || Flags::plastic) {
    StageTimer timer(stage_time_s_[int(StepStage::Fracture)]);
    record_breaks<Flags::plastic && Flags::fracture>();
  }
  // Contacts between automata that were never lattice neighbours, once something broke; the
  // neighbour lists (and the cylinders' candidates) are rebuilt only when something moved more
  // than half the skin since the last build, or bonds broke.
  const bool automaton_contacts = settings_.effects.contact && !breaks_.empty();
  if (automaton_contacts || !model_.cylinders.empty()) {
    StageTimer timer(stage_time_s_[int(StepStage::Contacts)]);
    if (neighbour_lists_stale()) rebuild_contacts();
    if (automaton_contacts)
      stages::cell_list_contact_forces<Flags::rotation>(
          model_.contacts, model_.automata, model_.materials, model_.geometry().size_m,
          friction_coefficient(), model_.geometry().contact_length_m(), contact_slip_work_);
  }
  if (!model_.cylinders.empty()) {
    StageTimer timer(stage_time_s_[int(StepStage::RigidBodies)]);
    stages::push_cylinders<Flags::rotation>(
        model_.cylinders, model_.automata, model_.materials, model_.geometry().size_m,
        model_.geometry().contact_length_m(), friction_coefficient(), lf_mid, dt_,
        {ext_fx_, ext_fy_, ext_torque_, ext_touched_, energy_.external_work, contact_slip_work_});
  }
  time_s_ += dt_;
  ++steps_;
  const double lf_new = load_factor();
  {
    StageTimer timer(stage_time_s_[int(StepStage::GatherKick)]);
    gather_and_kick<Flags::rotation>(lf_new, clock);
  }
  {
    StageTimer timer(stage_time_s_[int(StepStage::Grips)]);
    const AutomatonArrays& a = model_.automata;
    stages::grip_reactions(
        {prescribed_.data(), prescribed_.size(), a.motion.data(), a.mass.data(),
         a.prescribed_vx.data(), a.prescribed_vy.data(), a.fx.data(), a.fy.data(), a.dx_step.data(),
         a.dy_step.data(), grip_fx_.data(), grip_fy_.data()},
        lf_mid, lf_new, 0.5 * dt_, energy_.external_work);
  }
}

// ------------------------------------------------------------------------ stages of the step ----

double Solver::friction_coefficient() const {
  return settings_.effects.friction ? settings_.friction_coefficient : 0.0;
}

stages::StepClock Solver::step_clock() const {
  const double half_dt = 0.5 * dt_;
  return {dt_, half_dt,
          settings_.effects.damping ? std::exp(-settings_.damping_per_s * half_dt) : 1.0};
}

stages::FlaggedPairContext Solver::flagged_pair_context() {
  AutomatonArrays& a = model_.automata;
  PairArrays& p = model_.pairs;
  return {p,
          a,
          model_.materials,
          stages::motion_view_of(a, p),
          time_s_ + dt_,
          friction_coefficient(),
          settings_.effects.contact,
          model_.geometry().contact_length_m()};
}

template <class Flags>
void Solver::fused_sweep(double lf_mid, const stages::StepClock& clock) {
  AutomatonArrays& a = model_.automata;
  PairArrays& p = model_.pairs;
  const LatticeRuns& runs = *runs_;
  const stages::DriftView drift_view = stages::drift_view_of(a);
  const bool damping = settings_.effects.damping;
  // Neighbour lists are rebuilt when something moved more than half the skin since the last
  // build: the drift stage keeps the largest move of each chunk.
  const bool track_moves = settings_.effects.contact || !model_.cylinders.empty();
  const auto stage_drift = [&](std::size_t chunk) {
    const std::size_t b = chunk_begin_[chunk], e = chunk_begin_[chunk + 1];
    if (damping)
      stages::drift<Flags::rotation, true>(drift_view, b, e, lf_mid, clock);
    else
      stages::drift<Flags::rotation, false>(drift_view, b, e, lf_mid, clock);
    if (track_moves)
      chunk_move2_[chunk] = stages::largest_move2(a.ux.data(), a.uy.data(), ux_at_rebuild_.data(),
                                                  uy_at_rebuild_.data(), b, e);
  };
  const stages::MotionView motion = stages::motion_view_of(a, p);
  const stages::KinematicsView kinematics_view{motion,      p.state.data(),  p.nx.data(),
                                               p.ny.data(), p.deps_i.data(), p.deps_j.data()};
  const auto stage_kinematics = [&](std::size_t chunk) {
    const auto [first, last] = runs.pair_runs(chunk);
    stages::pair_kinematics<Flags::rotation>(kinematics_view, first, last);
  };
  // Δσ_mean = K_eff·(S/Ω)·Σ q·Δε_side (docs/theory/mca-formulation.md §4).
  const stages::MeanIncrementView mean_view{p.q_i.data(),         p.q_j.data(),
                                            p.deps_i.data(),      p.deps_j.data(),
                                            a.mean_factor.data(), a.mean_increment.data(),
                                            runs.zeros.data()};
  const auto stage_mean_stress = [&](std::size_t chunk) {
    const auto [first, last] = runs.face_runs(chunk);
    stages::mean_increment(mean_view, first, last);
  };
  const stages::PairUpdateView update_view{
      motion,       p.state.data(), a.mean_coupling.data(), a.mean_increment.data(), p.sigma.data(),
      p.tau.data(), p.dl.data()};
  const auto stage_pair_update = [&](std::size_t chunk) {
    const auto [first, last] = runs.pair_runs(chunk);
    stages::pair_update<Flags::rotation>(update_view, first, last);
  };
  const stages::FaceStressView stress_view = face_stress_view(a, p, runs);
  const stages::AutomatonUpdateView automaton_view{model_.materials.data(),
                                                   a.material.data(),
                                                   a.mean_increment.data(),
                                                   a.mean_stress.data(),
                                                   a.sxx.data(),
                                                   a.syy.data(),
                                                   a.sxy.data(),
                                                   a.szz.data(),
                                                   a.eq_plastic_strain.data(),
                                                   a.plastic_work.data(),
                                                   a.yielded.data(),
                                                   a.ret_centre.data(),
                                                   a.ret_centre_scale.data(),
                                                   a.ret_dev_scale.data(),
                                                   a.failed.data(),
                                                   model_.geometry().area_m2()};
  const double face_over_area = model_.geometry().contact_length_m() / model_.geometry().area_m2();
  const auto stage_automata = [&](std::size_t chunk) {
    const auto [first, last] = runs.face_runs(chunk);
    stages::averaged_stress(stress_view, first, last, face_over_area);  // the elastic trial
    stages::update_automata<Flags::plastic, Flags::fracture, Flags::plane_strain>(
        automaton_view, chunk_begin_[chunk], chunk_begin_[chunk + 1]);
  };
  // The linked bonds in unit-stride runs; then, in pair order, the few the kernel flags: bonds
  // that break now, and unlinked pairs (compression-only contact).
  const stages::BondForceView bond_view =
      bond_force_view(a, p, *runs_, deferred_pair_.data(), model_.geometry().contact_length_m());
  const stages::FlaggedPairContext flagged = flagged_pair_context();
  const auto stage_bond_forces = [&](std::size_t chunk) {
    const auto [first, last] = runs.pair_runs(chunk);
    stages::linked_bond_forces<Flags::plastic, Flags::fracture, Flags::rotation,
                               Flags::plane_strain>(bond_view, first, last);
    auto& events = chunk_breaks_[chunk];
    events.clear();
    const std::uint8_t* const finish = runs.needs_finish.data();
    for (std::size_t k = pair_chunk_begin_[chunk]; k < pair_chunk_begin_[chunk + 1]; ++k)
      if (finish[k]) stages::finish_flagged_pair<Flags::rotation>(flagged, k, events);
  };
  // Each automaton's lattice force, summed in slot order one chunk behind the bond forces, while
  // its pairs' forces are still in cache; gather_and_kick adds the cylinders' and the contacts'.
  const stages::GatherView gather_view = gather_view_of(a, p, runs);
  const auto stage_gather = [&](std::size_t chunk) {
    const auto [first, last] = runs.face_runs(chunk);
    stages::gather_forces<Flags::rotation>(gather_view, first, last);
  };
  const auto start = std::chrono::steady_clock::now();
  const std::array<WavefrontStage, 7> sweep{{{stage_drift, StageKind::Automaton},
                                             {stage_kinematics, StageKind::Pair},
                                             {stage_mean_stress, StageKind::Automaton},
                                             {stage_pair_update, StageKind::Pair},
                                             {stage_automata, StageKind::Automaton},
                                             {stage_bond_forces, StageKind::Pair},
                                             {stage_gather, StageKind::Automaton}}};
  std::fill(sweep_stage_s_.begin(), sweep_stage_s_.end(), 0.0);
  wavefront_->run(sweep, chunk_count_, settings_.threads, sweep_stage_s_.data());
  // The stages interleave: their wall time is the sweep's, shared by the time spent in each.
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  constexpr StepStage kSweepStage[] = {
      StepStage::Drift,    StepStage::Kinematics, StepStage::MeanStress, StepStage::PairUpdate,
      StepStage::Automata, StepStage::BondForces, StepStage::GatherKick};
  static_assert(std::size(kSweepStage) == sweep.size());
  double busy = 0;
  for (double sec : sweep_stage_s_) busy += sec;
  for (std::size_t t = 0; t < sweep_stage_s_.size(); ++t)
    stage_time_s_[int(kSweepStage[t % sweep.size()])] +=
        busy > 0 ? wall * sweep_stage_s_[t] / busy : 0.0;
}

template <bool Rotation, bool PlaneStrain>
void Solver::test_deferred_bonds() {
  // Serial, in pair order: the Drucker–Prager test of the bonds at surface automata, with the
  // fitted tensors interpolated to the contact point.
  const AutomatonArrays& a = model_.automata;
  const PairArrays& p = model_.pairs;
  const stages::FlaggedPairContext flagged = flagged_pair_context();
  auto& events = chunk_breaks_.back();
  for (const std::uint32_t k : deferred_pairs_) {
    if (p.state[k] != std::uint8_t(PairState::Linked)) continue;
    const std::uint32_t i = p.i[k], j = p.j[k];
    const double f = p.q_i[k] / (p.q_i[k] + p.q_j[k]);
    const mixture::PlaneStress3 c{a.sxx[i] + (a.sxx[j] - a.sxx[i]) * f,
                                  a.syy[i] + (a.syy[j] - a.syy[i]) * f,
                                  a.sxy[i] + (a.sxy[j] - a.sxy[i]) * f,
                                  PlaneStrain ? a.szz[i] + (a.szz[j] - a.szz[i]) * f : 0.0};
    if (mixture::drucker_prager_exceeded(c, p.compression_tension_ratio[k],
                                         p.compressive_strength_Pa[k])) {
      stages::finish_flagged_pair<Rotation>(flagged, k, events);
      mark_regather(i, j);
    }
  }
}

template <bool UltimateStrain>
void Solver::record_breaks() {
  // Serial, few events: the chunks' breaks in (i, j) order, whatever the pair storage order (two
  // breaks at one automaton in one step update its σ_mean in this order).
  const std::size_t first_new = breaks_.size();
  for (const auto& cb : chunk_breaks_) breaks_.insert(breaks_.end(), cb.begin(), cb.end());
  std::sort(
      breaks_.begin() + std::ptrdiff_t(first_new), breaks_.end(),
      [](const BreakEvent& x, const BreakEvent& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
  if constexpr (UltimateStrain) fail_automata_beyond_ultimate_strain();
  if (breaks_.size() > first_new) {
    apply_breaks(first_new);
    update_surface_set();
  }
}

bool Solver::neighbour_lists_stale() const {
  const double max_move2 = *std::max_element(chunk_move2_.begin(), chunk_move2_.end());
  const double half_skin = 0.5 * settings_.contact_skin * model_.geometry().size_m;
  return contacts_dirty_ || max_move2 > half_skin * half_skin ||
         cylinder_travel_since_rebuild_ > half_skin;
}

void Solver::mark_regather(std::uint32_t i, std::uint32_t j) {
  for (const std::uint32_t id : {i, j})
    regather_chunk_[std::size_t(std::upper_bound(chunk_begin_.begin(), chunk_begin_.end(), id) -
                                chunk_begin_.begin()) -
                    1] = 1;
}

template <bool Rotation>
void Solver::gather_and_kick(double lf_new, const stages::StepClock& clock) {
  // The sweep summed each automaton's lattice forces in slot order; a chunk with a pair whose
  // force changed after the sweep (a deferred surface bond that broke, the bonds of an automaton
  // beyond its ultimate strain) sums them again, the same call on the same forces as if it had
  // run here. Then the cylinders' and the cell-list contacts' forces, then the second half kick.
  AutomatonArrays& a = model_.automata;
  const ContactArrays& ct = model_.contacts;
  const LatticeRuns& runs = *runs_;
  const stages::KickView kick = stages::kick_view_of(a);
  const bool damping = settings_.effects.damping;
  const stages::GatherView gather_view = gather_view_of(a, model_.pairs, runs);
  parallel_chunks(chunk_count_, settings_.threads, [&](std::size_t chunk) {
    const std::size_t b = chunk_begin_[chunk], e = chunk_begin_[chunk + 1];
    if (regather_chunk_[chunk]) {
      const auto [first, last] = runs.face_runs(chunk);
      stages::gather_forces<Rotation>(gather_view, first, last);
      regather_chunk_[chunk] = 0;
    }
    double* afx = a.fx.data();
    double* afy = a.fy.data();
    double* atq = a.torque.data();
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
          if constexpr (Rotation) atq[i] += ct.torque[c];
        }
    if (damping)
      stages::kick<Rotation, true>(kick, b, e, lf_new, clock);
    else
      stages::kick<Rotation, false>(kick, b, e, lf_new, clock);
  });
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
      BreakEvent ev = stages::break_bond(p, model_.materials, a.material.data(), k,
                                         BreakCause::UltimateStrain, time_s_ + dt_);
      ev.failed_automaton = std::uint32_t(i);
      breaks_.push_back(ev);
      p.sigma[k] = p.tau[k] = 0.0;
      p.fx[k] = p.fy[k] = p.torque_i[k] = p.torque_j[k] = 0.0;
      mark_regather(p.i[k], p.j[k]);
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
  AutomatonArrays& a = model_.automata;
  const double d = model_.geometry().size_m, skin = settings_.contact_skin * d;
  for (auto& cyl : model_.cylinders) stages::update_cylinder_candidates(cyl, a, d, skin);
  cylinder_travel_since_rebuild_ = 0;
  // Automaton–automaton contacts only matter once something has broken.
  if (!breaks_.empty() && settings_.effects.contact)
    model_.contacts =
        stages::find_contacts(a, model_.pairs, model_.contacts, d * (1.0 + settings_.contact_skin));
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
        const stages::PenaltyLaw law = stages::automaton_contact_law(mi, mj, p.contact_gap_m[k]);
        elastic += stages::normal_energy(law, p.sigma[k], S);
        // The tangential spring of a frictional contact.
        if (p.tau[k] != 0.0) elastic += stages::tangent_energy(law, p.tau[k], S);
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
  for (double s : stage_time_s_) total += s;
  os << "phase timers (" << steps_ << " steps, " << model_.automaton_count() << " automata):\n";
  for (int k = 0; k < int(StepStage::Count); ++k) {
    if (stage_time_s_[k] <= 0) continue;
    char buf[128];
    std::snprintf(buf, sizeof buf, "  %-12s %9.3f s  %5.1f %%\n", to_string(StepStage(k)),
                  stage_time_s_[k], total > 0 ? 100.0 * stage_time_s_[k] / total : 0.0);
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
