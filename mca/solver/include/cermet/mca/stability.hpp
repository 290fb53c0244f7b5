#pragma once
// The stability limit of the time step and the scenes the solver cannot run
// (docs/theory/integration.md §2): the safety factor k of Δt = k·d/c_max at which the automata's
// fastest spin mode reaches ω·Δt = 2 (velocity Verlet's limit), the margin the scene keeps below
// it, and near-incompressible plane strain, which is refused.
#include <string>

#include "cermet/mca/model.hpp"
#include "cermet/mixture/material_law.hpp"

namespace cermet::mca {

/// Largest k any scene may ask for (the schema's range of mca.time_step_safety): above the
/// rotational limit of every material in range once the margin is applied, and below the
/// translational limits measured up to ν = 0.49 (integration.md §2).
inline constexpr double kMaxSafety = 1.0;
/// Share of the spin mode's limit a scene may use (integration.md §2: measured instability at
/// 0.976–0.981 of the limit, where Verlet's energy error of the fastest mode diverges).
inline constexpr double kStabilityMargin = 0.9;
/// Largest Poisson's ratio of a material in plane strain (integration.md §2: beyond it the
/// loaded lattice blows up at any k).
inline constexpr double kMaxPlaneStrainPoisson = 0.35;

/// k at which the fastest spin mode of `model` reaches ω·Δt = 2: ω² ≤ max_i Σ_faces H·S·d / J_i
/// (the row sums of the spin stiffness, Gershgorin; H = 2·G_i·G_j/(G_i + G_j) of each linked
/// pair), the uniform rotation of an interior automaton attaining it; with the model's time-step
/// wave speed (mass scaling included). One material: k = (2/√28.8)·c_P/c_S.
double rotational_limit_safety(const Model& model);

/// k a scene may use for `model`: min(kMaxSafety, kStabilityMargin · rotational limit).
double accepted_safety(const Model& model);

/// Throws io::InputError naming `origin` (where k was set), mca.time_step_safety, the limit for
/// these materials and the margin when `safety` exceeds accepted_safety(model).
void check_time_step_safety(const Model& model, double safety, const std::string& origin);

/// Throws io::InputError naming the material's file and material.poisson_ratio when a material
/// of `law` is beyond kMaxPlaneStrainPoisson in plane strain.
void check_plane_strain_poisson(const mixture::MaterialLaw& law, scene::PlaneModel plane,
                                const std::string& binder_file, const std::string& ceramic_file);

}  // namespace cermet::mca
