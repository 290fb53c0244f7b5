#pragma once
// The explicit MCA solver: velocity Verlet (kick–drift–kick) for translations and spins, with the
// time step split into named stages (after LAMMPS's Verlet::run), each timed (StepStage):
//   drift → pair kinematics → mean-stress increments → pair elastic update → automaton tensors and
//   plasticity → bond forces and fracture → lattice-force gather → contacts → rigid bodies →
//   their forces added → kick → grips.
// The first seven run fused, chunk by chunk, in one sweep over the automata (wavefront.hpp); the
// stage functions are in src/stages/. Effects are decided once (docs/theory/file-contract.md §5):
// plasticity, fracture, rotation and the plane model select one of 16 compiled kernels for the
// lattice stages (the others are compiled per rotation only); damping selects a compiled variant
// of the kicks. Contact and friction cost nothing until something breaks: cell-list contacts
// start with the first break, and the unlinked lattice pairs are the few the bond kernel flags.
#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "cermet/mca/boundary_stress.hpp"
#include "cermet/mca/effects.hpp"
#include "cermet/mca/energy.hpp"
#include "cermet/mca/fracture_record.hpp"
#include "cermet/mca/model.hpp"
#include "cermet/mca/velocity_program.hpp"

namespace cermet::mca {

struct SolverSettings {
  Effects effects;
  double time_step_safety = 0.25;     ///< k in Δt = k·d/c_max (docs/theory/integration.md §2)
  double damping_per_s = 0;           ///< η: F_damp = −η·m·v (effects.damping)
  double friction_coefficient = 0.3;  ///< μ of unlinked contacts (effects.friction)
  double contact_skin = 0.3;          ///< cell-list skin, fraction of d
  double load_ramp_time_s = 0;        ///< half-cosine ramp of prescribed velocities
  /// When set, prescribed velocities follow it instead of the ramp (load–unload–reload).
  std::shared_ptr<const VelocityProgram> velocity_program;
  int threads = 1;
  /// Smallest chunk of the fused sweep (automata; wavefront.hpp). Results do not depend on it
  /// (a test runs one chunk for all the automata against the default); the speed does.
  std::size_t min_chunk_automata = 512;
  /// Longest unit-stride run of the lattice kernels (docs/theory/kernel-layout.md). 1 runs every
  /// pair and automaton through the kernels' scalar remainder: the reference the vector loops are
  /// tested against (bitwise).
  std::size_t max_run_length = std::size_t(-1);
  /// Stop with io::NumericalError when kinetic + elastic energy exceeds this multiple of the
  /// energy put in (initial + external work) plus a floor: the signature of an instability.
  double energy_blowup_factor = 1.5;
  /// The tensor of surface automata for the fracture criterion and the outputs
  /// (docs/theory/boundary-stress.md §4); the dynamics (forces, return map) are the same for both.
  BoundaryStress boundary_stress = BoundaryStress::FaceCorrected;
};

/// The stages of one time step, for the timers.
enum class StepStage : int {
  Drift,
  Kinematics,
  MeanStress,
  PairUpdate,
  Automata,
  BondForces,
  Contacts,
  RigidBodies,
  GatherKick,  ///< each automaton's force from its pairs, then the second half kick
  Grips,       ///< the grips' reactions and work
  Fracture,
  Count
};
const char* to_string(StepStage p);

struct LatticeRuns;
class Wavefront;
namespace stages {
struct StepClock;
struct FlaggedPairContext;
}  // namespace stages
class StateStream;

class Solver {
 public:
  /// Checks Δt against the stability limit (io::NumericalError) and prepares the kernel.
  Solver(Model& model, const SolverSettings& settings);
  ~Solver();

  void step();                 ///< one time step
  void run_steps(long count);  ///< several

  double time_s() const { return time_s_; }
  long step_count() const { return steps_; }
  double time_step_s() const { return dt_; }
  /// Factor of the prescribed velocities now: the ramp (0…1), or the velocity program's f(t).
  double load_factor() const;
  double load_factor_at(double t_s) const;  ///< the same at time t

  /// Recomputes kinetic and elastic energy and checks for NaN and blow-up (io::NumericalError).
  const EnergyLedger& update_energy();
  const EnergyLedger& energy() const { return energy_; }

  const std::vector<BreakEvent>& breaks() const { return breaks_; }
  std::array<long, 4> broken_by_type() const;  ///< indexed by mixture::PairType
  /// Force the grips exert on the automata of group g (N/m): the reaction that keeps them at
  /// their prescribed velocity, summed in id order.
  std::array<double, 2> group_reaction(int group) const;

  /// Wall-clock seconds spent per stage so far.
  std::array<double, std::size_t(StepStage::Count)> stage_seconds() const { return stage_time_s_; }
  std::string timing_report() const;

  Model& model() { return model_; }
  const Model& model() const { return model_; }
  const SolverSettings& settings() const { return settings_; }

  /// Automaton stress tensors need a pass after construction for snapshots at t = 0.
  void refresh_tensors();
  /// Rebuilds the cell-list contacts and rigid-body candidates now (normally done when something
  /// moved more than half the skin); public for the cell-list-vs-brute-force test.
  void rebuild_neighbour_lists() { rebuild_contacts(); }

  /// Saves or loads (state_stream.hpp) what the solver carries from one step to the next beside
  /// the model's arrays: time, step count, energy ledger, break record, neighbour-list bookkeeping
  /// and the grips' last forces (docs/theory/checkpoint-restart.md). Loading requires a solver
  /// built from the same scene (the checkpoint checks it).
  void checkpoint_state(StateStream& stream);

 private:
  // Construction, in order: Δt from the stability limit, the compiled kernel of the effects, the
  // chunks and unit-stride runs of the fused sweep, the per-automaton copies of material constants
  // and the list of prescribed automata.
  void set_time_step();
  void select_kernel();
  void build_sweep();
  void cache_automaton_constants();
  template <class Flags>
  void step_impl();
  // The stages of step_impl (solver.cpp), in step order.
  template <class Flags>
  void fused_sweep(double load_factor_mid, const stages::StepClock& clock);
  template <bool Rotation, bool PlaneStrain>
  void test_deferred_bonds();
  template <bool UltimateStrain>
  void record_breaks();
  bool neighbour_lists_stale() const;
  template <bool Rotation>
  void gather_and_kick(double load_factor_new, const stages::StepClock& clock);
  /// Flags the chunks of automata i and j: a pair of theirs changed its force after the sweep
  /// summed it, so gather_and_kick sums their chunks' lattice forces again.
  void mark_regather(std::uint32_t i, std::uint32_t j);
  double friction_coefficient() const;  ///< μ, 0 with effects.friction off
  stages::StepClock step_clock() const;
  stages::FlaggedPairContext flagged_pair_context();
  void rebuild_contacts();
  void apply_breaks(std::size_t first_new);
  void fail_automata_beyond_ultimate_strain();
  /// The automata of the specimen's own boundaries that keep all their bonds (those the patch fit
  /// serves), the linked pairs that touch them (whose fracture test waits for the fit) and the
  /// fit weights; rebuilt when bonds break.
  void update_surface_set();
  /// Overwrites the tensors of the surface automata with their patch fit (where it is defined;
  /// it reads interior automata only, so the order does not matter).
  void fit_surface_stresses();

  Model& model_;
  SolverSettings settings_;
  double dt_ = 0;
  double time_s_ = 0;
  long steps_ = 0;
  void (Solver::*kernel_)() = nullptr;
  EnergyLedger energy_;
  std::vector<BreakEvent> breaks_;
  std::array<double, std::size_t(StepStage::Count)> stage_time_s_{};
  // Cell-list bookkeeping: displacement since the last rebuild.
  std::vector<double> ux_at_rebuild_, uy_at_rebuild_;
  std::vector<double> ext_fx_, ext_fy_, ext_torque_;  // rigid-body forces on automata
  // The fused sweep (wavefront.hpp): chunks of automata and the pairs that start in each.
  std::size_t chunk_count_ = 0;
  std::vector<std::size_t> chunk_begin_;               ///< chunk_count_ + 1 automaton offsets
  std::vector<std::size_t> pair_chunk_begin_;          ///< chunk_count_ + 1 pair offsets
  std::vector<std::vector<BreakEvent>> chunk_breaks_;  ///< this step's breaks, per chunk
  std::vector<double> chunk_move2_;  ///< largest squared move since the last rebuild, per chunk
  std::vector<std::uint8_t>
      regather_chunk_;                 ///< chunks whose lattice forces changed after the sweep
  std::vector<double> sweep_stage_s_;  ///< per thread and stage, seconds of the current sweep
  std::unique_ptr<Wavefront> wavefront_;
  std::vector<std::uint32_t> ext_touched_;  ///< automata a cylinder pushes this step (sorted)
  bool any_plastic_ = false;
  bool contacts_dirty_ = true;
  double cylinder_travel_since_rebuild_ = 0;
  double contact_slip_work_ = 0;           ///< cumulative slip work of the cell-list contacts (J/m)
  std::vector<std::uint32_t> prescribed_;  ///< automata with a prescribed component
  std::vector<double> grip_fx_, grip_fy_;  ///< their grip forces of the last step
  std::unique_ptr<LatticeRuns> runs_;      ///< unit-stride runs of each chunk
  // mca.boundary_stress = patch_fit: the surface automata and their fits (weights of surface n in
  // [fit_begin_[n], fit_begin_[n + 1]); none: the fit is undefined there), the pairs whose
  // Drucker–Prager test runs after the sweep (deferred_pair_ flags them for the bond kernel).
  std::vector<std::uint32_t> surface_automata_, deferred_pairs_, fit_begin_;
  std::vector<FitWeight> fit_weights_;
  std::vector<std::uint8_t> deferred_pair_, surface_flag_;
  std::vector<std::uint8_t> initial_links_;  ///< linked faces of each automaton at the start
};

}  // namespace cermet::mca
