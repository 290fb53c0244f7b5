#pragma once
// The solver's state as structures of arrays (as Cabana lays out particles). Automata are numbered
// by global id in row-major lattice order; pairs (i < j) are stored row by row and, within a row,
// direction by direction (docs/theory/kernel-layout.md), so that the pair loops read both automata
// with unit stride. Every per-step kernel either loops over pairs writing per-pair results, or over
// automata gathering from their pairs in a fixed order (by neighbour id): no scatter, so 1 and 2
// threads give bitwise identical results and the state packs cleanly for a future ghost exchange.
#include <cstdint>
#include <vector>

namespace cermet::mca {

/// Motion constraints of an automaton (bit flags).
enum Motion : std::uint8_t {
  kFree = 0,
  kPrescribedX = 1,  ///< x velocity prescribed (grip)
  kPrescribedY = 2,  ///< y velocity prescribed
  kFixedSpin = 4,    ///< no rotation
};

/// for_each_field(f) of a structure of arrays on const and non-const objects alike, from the one
/// list of its fields (Derived::for_each_field_of): what resize(), the memory figure, the
/// checkpoint and the tests iterate.
template <class Derived>
struct FieldList {
  template <class F>
  void for_each_field(F&& f) {
    Derived::for_each_field_of(static_cast<Derived&>(*this), f);
  }
  template <class F>
  void for_each_field(F&& f) const {
    Derived::for_each_field_of(static_cast<const Derived&>(*this), f);
  }
};

struct AutomatonArrays : FieldList<AutomatonArrays> {
  // Kinematics. Position = reference + displacement: differences of small displacements keep
  // the pair kinematics accurate to round-off at any specimen size.
  std::vector<double> ref_x, ref_y;                   ///< reference centre (m)
  std::vector<double> ux, uy;                         ///< displacement (m)
  std::vector<double> vx, vy;                         ///< velocity (m/s)
  std::vector<double> omega;                          ///< spin (rad/s)
  std::vector<double> theta;                          ///< accumulated rotation (rad), for output
  std::vector<double> dx_step, dy_step, dtheta_step;  ///< increments of the current step
  // Forces (gathered each step), per unit thickness.
  std::vector<double> fx, fy, torque;
  // Inertia.
  std::vector<double> mass, inv_mass, inv_inertia;
  // Material and structure.
  std::vector<std::uint16_t> material;  ///< index into the kernel-material table
  // Copies of the material constants the pair loops need, per automaton: contiguous loads
  // instead of a dependent gather through the table (set by the solver, constant in a run).
  std::vector<double> shear_Pa, inv_shear_Pa, mean_coupling, mean_factor;  ///< G, 1/G, D, K_eff·S/Ω
  std::vector<std::uint8_t> phase;                                         ///< mixture::Phase
  std::vector<float> tic_fraction;
  std::vector<std::int32_t> particle;
  // Boundary conditions.
  std::vector<std::uint8_t> motion;                  ///< Motion flags
  std::vector<double> prescribed_vx, prescribed_vy;  ///< at full load (times the ramp factor)
  std::vector<std::uint8_t> group;                   ///< scene label (grips, gauges); 0 = none
  // Stress state. s* is the averaged tensor after the step (corrected for missing faces);
  // sigma_zz is a state variable in plane strain; mean_stress is the incrementally tracked
  // σ_mean of docs/theory/mca-formulation.md §4 that drives the many-body term.
  std::vector<double> sxx, syy, sxy, szz;
  std::vector<double> mean_stress;
  std::vector<double> eq_plastic_strain;
  // Per-step scratch of the many-body and plasticity phases.
  std::vector<double> mean_increment;                               ///< Δσ_mean
  std::vector<double> ret_centre, ret_centre_scale, ret_dev_scale;  ///< return map of the step
  std::vector<std::uint8_t> yielded;                                ///< yielded in the current step
  std::vector<std::uint16_t> broken_bonds;
  std::vector<std::uint8_t> failed;  ///< exceeded its ultimate strain: all bonds released
  // Cumulative dissipation per automaton (J per m thickness; summed in id order for the ledger).
  // plastic_work: Σ_steps Ω·σ:Δε_p of the automaton's return map, never negative and never
  // decreasing (docs/theory/plastic-dissipation.md §2); damping_work: what damping took.
  std::vector<double> plastic_work, damping_work;
  // Adjacency: CSR into pair slots. Each entry is a pair index; the top bit says that this
  // automaton is the pair's j.
  std::vector<std::uint32_t> slot_begin;  ///< size() + 1
  std::vector<std::uint32_t> slots;

  std::size_t size() const { return ref_x.size(); }
  void resize(std::size_t n);

  /// Calls f(name, vector, initial value) for every per-automaton array (not the adjacency, which
  /// build_model makes): the one list that resize(), the memory figure and the checkpoint use.
 private:
  friend FieldList;
  template <class Self, class F>
  static void for_each_field_of(Self& a, F& f) {
    f("ref_x", a.ref_x, 0.0);
    f("ref_y", a.ref_y, 0.0);
    f("ux", a.ux, 0.0);
    f("uy", a.uy, 0.0);
    f("vx", a.vx, 0.0);
    f("vy", a.vy, 0.0);
    f("omega", a.omega, 0.0);
    f("theta", a.theta, 0.0);
    f("dx_step", a.dx_step, 0.0);
    f("dy_step", a.dy_step, 0.0);
    f("dtheta_step", a.dtheta_step, 0.0);
    f("fx", a.fx, 0.0);
    f("fy", a.fy, 0.0);
    f("torque", a.torque, 0.0);
    f("mass", a.mass, 0.0);
    f("inv_mass", a.inv_mass, 0.0);
    f("inv_inertia", a.inv_inertia, 0.0);
    f("material", a.material, std::uint16_t(0));
    f("shear_Pa", a.shear_Pa, 0.0);
    f("inv_shear_Pa", a.inv_shear_Pa, 0.0);
    f("mean_coupling", a.mean_coupling, 0.0);
    f("mean_factor", a.mean_factor, 0.0);
    f("phase", a.phase, std::uint8_t(0));
    f("tic_fraction", a.tic_fraction, 0.0f);
    f("particle", a.particle, std::int32_t(-1));
    f("motion", a.motion, std::uint8_t(kFree));
    f("prescribed_vx", a.prescribed_vx, 0.0);
    f("prescribed_vy", a.prescribed_vy, 0.0);
    f("group", a.group, std::uint8_t(0));
    f("sxx", a.sxx, 0.0);
    f("syy", a.syy, 0.0);
    f("sxy", a.sxy, 0.0);
    f("szz", a.szz, 0.0);
    f("mean_stress", a.mean_stress, 0.0);
    f("eq_plastic_strain", a.eq_plastic_strain, 0.0);
    f("mean_increment", a.mean_increment, 0.0);
    f("ret_centre", a.ret_centre, 0.0);
    f("ret_centre_scale", a.ret_centre_scale, 1.0);
    f("ret_dev_scale", a.ret_dev_scale, 1.0);
    f("yielded", a.yielded, std::uint8_t(0));
    f("broken_bonds", a.broken_bonds, std::uint16_t(0));
    f("failed", a.failed, std::uint8_t(0));
    f("plastic_work", a.plastic_work, 0.0);
    f("damping_work", a.damping_work, 0.0);
  }
};

inline constexpr std::uint32_t kSlotIsJ = 0x80000000u;
inline constexpr std::uint32_t kSlotIndexMask = 0x7fffffffu;

enum class PairState : std::uint8_t { Linked = 0, Unlinked = 1 };

struct PairArrays : FieldList<PairArrays> {
  std::vector<std::uint32_t> i, j;
  std::vector<double> q_i, q_j;    ///< centre-to-contact distances (m); r = q_i + q_j
  std::vector<double> sigma, tau;  ///< specific normal and shear force (Pa), equal on both sides
  std::vector<double> nx, ny;      ///< unit normal i → j (current)
  std::vector<double> dl;  ///< unlinked pairs: this step's tangential relative displacement (m)
  std::vector<double> deps_i, deps_j;           ///< predictor side strains of this step
  std::vector<double> compressive_strength_Pa;  ///< σ_c of the bond
  /// a = σ_c/σ_t of the bond (Drucker–Prager; not the scene's interface.strength_ratio
  /// σ_t^bound/σ_t^NiCr).
  std::vector<double> compression_tension_ratio;
  std::vector<double> contact_gap_m;  ///< unlinked: unstressed contact distance r0
  std::vector<std::uint8_t> state;    ///< PairState
  std::vector<std::uint8_t> type;     ///< mixture::PairType
  /// Unlinked pairs in contact: cumulative friction (slip) work S·|τ|·|Δs| (J/m), never negative
  /// (docs/theory/plastic-dissipation.md §4).
  std::vector<double> slip_work;
  // Per-pair results gathered by the automata: force on i (j receives the opposite), torques.
  std::vector<double> fx, fy, torque_i, torque_j;

  std::size_t size() const { return i.size(); }
  void resize(std::size_t n);

  /// Calls f(name, vector, initial value) for every per-pair array: the one list of resize(), the
  /// memory figure and the checkpoint.
 private:
  friend FieldList;
  template <class Self, class F>
  static void for_each_field_of(Self& p, F& f) {
    f("i", p.i, std::uint32_t(0));
    f("j", p.j, std::uint32_t(0));
    f("q_i", p.q_i, 0.0);
    f("q_j", p.q_j, 0.0);
    f("sigma", p.sigma, 0.0);
    f("tau", p.tau, 0.0);
    f("nx", p.nx, 0.0);
    f("ny", p.ny, 0.0);
    f("dl", p.dl, 0.0);
    f("deps_i", p.deps_i, 0.0);
    f("deps_j", p.deps_j, 0.0);
    f("compressive_strength_Pa", p.compressive_strength_Pa, 0.0);
    f("compression_tension_ratio", p.compression_tension_ratio, 0.0);
    f("contact_gap_m", p.contact_gap_m, 0.0);
    f("state", p.state, std::uint8_t(0));
    f("type", p.type, std::uint8_t(0));
    f("slip_work", p.slip_work, 0.0);
    f("fx", p.fx, 0.0);
    f("fy", p.fy, 0.0);
    f("torque_i", p.torque_i, 0.0);
    f("torque_j", p.torque_j, 0.0);
  }
};

/// Unlinked contacts between automata that are not lattice neighbours, found by the cell list.
struct ContactArrays : FieldList<ContactArrays> {
  std::vector<std::uint32_t> i, j;               ///< i < j, sorted
  std::vector<double> tau;                       ///< tangential history (friction)
  std::vector<double> fx, fy, torque;            ///< force on i, torque on each (equal arms r/2)
  std::vector<double> energy;                    ///< stored penalty energy (J/m), for the balance
  std::vector<std::uint32_t> slot_begin, slots;  ///< per automaton CSR, top bit = is j

  std::size_t size() const { return i.size(); }
  /// Calls f(name, vector) for every array: the list of the memory figure and the checkpoint.
 private:
  friend FieldList;
  template <class Self, class F>
  static void for_each_field_of(Self& c, F& f) {
    f("i", c.i);
    f("j", c.j);
    f("tau", c.tau);
    f("fx", c.fx);
    f("fy", c.fy);
    f("torque", c.torque);
    f("energy", c.energy);
    f("slot_begin", c.slot_begin);
    f("slots", c.slots);
  }
};

}  // namespace cermet::mca
