#pragma once
// What the structure generator needs from a scene (SI units inside), the scene keys that carry it,
// and the error the generator raises when a scene asks for something it cannot build.
//
// Scene sections: [specimen] (shared, scene/specimen.hpp), [structure], [interface],
// [modified_layer], [nano], [import]. The [interface] strength keys and the [nano] hardening law
// belong to the material law (mixture::declare_material_law_parameters), which programs declare
// beside these.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "cermet/io/errors.hpp"
#include "cermet/io/parameters.hpp"
#include "cermet/mixture/transition_profile.hpp"
#include "cermet/scene/specimen.hpp"

namespace cermet::structure {

/// TiC mesoparticles, "close to spherical" (paper Fig. 2).
struct PackingParameters {
  double pixel_size_m = 0.1e-6;  ///< h: the map's pixel, also the finest automaton size
  std::uint64_t seed = 1;
  double tic_fraction = 0.5;         ///< target area fraction of mesoparticles
  double diameter_m = 3e-6;          ///< mean equivalent-area diameter D
  double size_deviation = 0.1;       ///< every diameter within D·(1 ± size_deviation)
  double shape_perturbation = 0.05;  ///< largest relative deviation of the radius from a circle
  double min_gap_m = 0.3e-6;         ///< smallest binder width between two particles' surfaces
};

enum class InterfaceKind { Narrow, Wide };

/// How a wide zone forms (interface.zone_placement; docs/theory/graded-zones.md §2–§3). With a
/// fixed profile and width there is nothing else to choose: conserving TiC fixes how deep the zone
/// reaches into the particle, so the key names the mechanism, not a position.
///   Outward: the zone grows from the original surface into the binder; the particle keeps every
///     pixel, so the zone adds TiC.
///   Dissolution: the particle dissolves into the binder melt; TiC is conserved particle by
///     particle, and each zone's depth is the unique one at which the particle loses what its
///     zone gains (found by bisection). The default (§6 says why).
enum class ZonePlacement { Outward, Dissolution };
const char* to_string(ZonePlacement p);

/// Narrow: a sharp particle–binder boundary (its strength is the material law's business).
/// Wide: a graded zone around each mesoparticle with c(s) from the profile (paper Fig. 4).
struct InterfaceParameters {
  InterfaceKind kind = InterfaceKind::Narrow;
  std::optional<mixture::TransitionProfile> profile;  ///< set for Wide
  /// How a wide zone forms (above; interface_zone.hpp). Also the scene key's default.
  ZonePlacement zone_placement = ZonePlacement::Dissolution;
};

/// Which specimen face the electron beam treated: depths are measured from it.
enum class Surface { Top, Bottom };
const char* to_string(Surface s);

/// Modified surface layer: "dissolution and precipitation" (paper section 2, Fig. 3).
struct ModifiedLayerParameters {
  bool enabled = false;
  double dissolved_fraction = 0.1;   ///< of each treated mesoparticle's TiC
  double deposit_distance_m = 1e-6;  ///< secondaries lie within this distance of the parent
  double secondary_min_m = 0.2e-6;   ///< equivalent diameter range of secondary particles
  double secondary_max_m = 0.3e-6;
  double depth_m = std::numeric_limits<double>::infinity();  ///< treated particles' centre depth
  Surface surface = Surface::Top;
};

enum class NanoProfile { Uniform, Decay };

/// Implicit ~60–75 nm TiC in the binder: the content n per binder (and transition) pixel.
struct NanoParameters {
  double content = 0;  ///< n at the treated surface (uniform: everywhere)
  NanoProfile profile = NanoProfile::Uniform;
  double decay_depth_m = 5e-6;  ///< Decay: n = content·exp(−depth/decay_depth)
};

struct StructureParameters {
  scene::Specimen specimen;
  PackingParameters packing;
  InterfaceParameters interface;
  ModifiedLayerParameters modified_layer;
  NanoParameters nano;
};

/// Declares [specimen], [structure], [interface] kind/width/profile, [modified_layer], [nano]
/// content/profile, [import].
void declare_structure_parameters(io::ParameterSchema& schema);
/// Reads and cross-checks the keys (e.g. min_gap_um ≥ pixel_um); throws io::InputError naming the
/// key; reads the profile table when one is asked for.
StructureParameters read_structure_parameters(const io::Parameters& params);

/// A scene the generator cannot build (the fraction cannot be packed, no room for secondaries):
/// carries the key to blame, so that the caller can name where that key was set.
class InfeasibleInput : public io::InputError {
 public:
  InfeasibleInput(std::string key, std::string what, std::string accepted);
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }
  const std::string& accepted() const { return accepted_; }

 private:
  std::string key_, reason_, accepted_;
};

/// Runs `build()`; an InfeasibleInput it throws is re-raised as an io::InputError that names where
/// the scene set the blamed key ("scene.ini:7: structure.tic_fraction: cannot reach ...").
template <class Build>
auto blame_scene(const io::Parameters& params, Build&& build) -> decltype(build()) {
  try {
    return build();
  } catch (const InfeasibleInput& e) {
    params.fail(e.key(), e.reason(), e.accepted());
  }
}

}  // namespace cermet::structure
