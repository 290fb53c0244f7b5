#include "cermet/structure/structure_parameters.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace cermet::structure {

const char* to_string(Surface s) { return s == Surface::Top ? "top" : "bottom"; }

const char* to_string(ZonePlacement p) {
  return p == ZonePlacement::Outward ? "outward" : "dissolution";
}

InfeasibleInput::InfeasibleInput(std::string key, std::string what, std::string accepted)
    : io::InputError(io::input_message("structure", key, what, accepted)),
      key_(std::move(key)),
      reason_(std::move(what)),
      accepted_(std::move(accepted)) {}

void declare_structure_parameters(io::ParameterSchema& s) {
  scene::declare_specimen_parameters(s);
  const double big = 1e5;
  const long max_seed = std::numeric_limits<long>::max();

  s.real("structure.pixel_um", 0.1, 0.0, 10.0, "um",
         "Pixel size h of the phase map (paper: automaton size d = 0.1-0.3 um)", true);
  s.integer("structure.seed", 1, 0, max_seed, "Random seed: the same seed gives the same map");
  s.real("structure.tic_fraction", 0.5, 0.0, 1.0, "",
         "Target area fraction of TiC mesoparticles (paper: 0.5)");
  s.real("structure.particle_diameter_um", 3.0, 0.0, 1e3, "um",
         "Mean equivalent-area diameter D of the mesoparticles (paper: 3 um)", true);
  s.real("structure.size_deviation", 0.1, 0.0, 0.5, "",
         "Largest relative deviation of a diameter from D (paper: 0.1)");
  s.real("structure.shape_perturbation", 0.05, 0.0, 0.3, "",
         "Largest relative deviation of a particle's radius from a circle (Fourier modes 2-4)");
  s.real("structure.min_gap_um", 0.3, 0.0, 1e3, "um",
         "Smallest binder width between two mesoparticles (at least pixel_um, so that particles "
         "never touch)");

  s.choice("interface.kind", "narrow", {"narrow", "wide"},
           "narrow: sharp particle-binder boundary; wide: graded transition zone (paper Fig. 4)");
  s.real("interface.width_um", 0.8, 0.0, big, "um",
         "Width w of a wide zone (paper: ~0.8 um); profile = table takes the table's last distance",
         true);
  s.choice(
      "interface.profile", "linear", {"linear", "power", "table"},
      "TiC fraction across a wide zone: linear 1 - s/w, power (1 - s/w)^p, or a measured table");
  s.choice("interface.zone_placement", to_string(InterfaceParameters{}.zone_placement),
           {to_string(ZonePlacement::Outward), to_string(ZonePlacement::Dissolution)},
           "How a wide zone forms: outward = grows from the particle surface into the binder "
           "(the particle keeps all its TiC, so the zone adds TiC); dissolution = the particle "
           "dissolves into the binder, TiC conserved per particle (the depth the zone reaches "
           "into the particle follows from the profile and is reported; "
           "docs/theory/graded-zones.md)");
  s.real("interface.profile_exponent", 2.0, 0.0, 100.0, "", "p of profile = power", true);
  s.path("interface.profile_table", "",
         "CSV (distance_um, ti_content) of a measured profile, for profile = table", true);

  s.boolean("modified_layer.enabled", false,
            "Dissolve part of each mesoparticle and re-deposit it as secondary submicron TiC");
  s.real("modified_layer.dissolved_fraction", 0.1, 0.0, 0.9, "",
         "Fraction of each treated mesoparticle's TiC removed from its outermost parts");
  s.real("modified_layer.deposit_distance_um", 1.0, 0.0, big, "um",
         "Secondary particles lie in binder within this distance of their parent's surface", true);
  s.real_list("modified_layer.secondary_size_um", "0.2, 0.3", 0.0, 100.0, "um",
              "Equivalent diameter of secondary particles: 'min, max' (uniform) or one value "
              "(paper: 0.2-0.3 um; at least one pixel each)");
  s.real("modified_layer.depth_um", 0.0, 0.0, big, "um",
         "Treat particles whose centre lies this deep below the surface (absent: whole specimen)",
         true)
      .optional();
  s.choice("modified_layer.surface", "top", {"top", "bottom"},
           "The electron-beam treated face; depths of the layer and of the nano decay start here");

  s.real("nano.content", 0.0, 0.0, 1.0, "",
         "Nanoparticle content n of the binder at the treated surface (0: none)");
  s.choice("nano.profile", "uniform", {"uniform", "decay"},
           "uniform: n everywhere; decay: n exp(-depth/decay_depth_um) from the treated surface");
  s.real("nano.decay_depth_um", 5.0, 0.0, big, "um", "Decay length of the nano content", true);

  s.path("import.image", "",
         "Segmented micrograph (PGM/PPM/PNG) to start from instead of packing (or --import)", true);
  s.text("import.grey_levels", "0:tic,200:binder,255:void",
         "Grey level to phase mapping of the image; the nearest listed level wins");
}

namespace {

mixture::TransitionProfile read_profile(const io::Parameters& p) {
  const std::string kind = p.text("interface.profile");
  const double width_m = p.real("interface.width_um") * 1e-6;
  if (kind == "linear") return mixture::TransitionProfile::linear(width_m);
  if (kind == "power")
    return mixture::TransitionProfile::power_law(width_m, p.real("interface.profile_exponent"));
  if (!p.has("interface.profile_table"))
    p.fail("interface.profile_table", "required with interface.profile = table",
           "a CSV file with columns distance_um,ti_content");
  try {
    return mixture::TransitionProfile::read_csv(p.path("interface.profile_table"));
  } catch (const io::InputError& e) {
    // An unreadable file is already reported with the key; a bad row is reported with the table's
    // line and column, so name the scene key as well.
    if (std::string(e.what()).find("interface.profile_table") != std::string::npos) throw;
    throw io::InputError(io::input_message(p.origin("interface.profile_table"),
                                           "interface.profile_table", e.what()));
  }
}

std::string um(double v_m) {
  std::ostringstream os;
  os << v_m * 1e6;
  return os.str();
}

}  // namespace

StructureParameters read_structure_parameters(const io::Parameters& p) {
  StructureParameters s;
  s.specimen = scene::read_specimen(p);

  auto& pk = s.packing;
  pk.pixel_size_m = p.real("structure.pixel_um") * 1e-6;
  pk.seed = std::uint64_t(p.integer("structure.seed"));
  pk.tic_fraction = p.real("structure.tic_fraction");
  pk.diameter_m = p.real("structure.particle_diameter_um") * 1e-6;
  pk.size_deviation = p.real("structure.size_deviation");
  pk.shape_perturbation = p.real("structure.shape_perturbation");
  pk.min_gap_m = p.real("structure.min_gap_um") * 1e-6;
  if (pk.min_gap_m < pk.pixel_size_m)
    p.fail("structure.min_gap_um",
           um(pk.min_gap_m) + " is below the pixel size: particles could touch",
           ">= structure.pixel_um = " + um(pk.pixel_size_m));
  if (pk.diameter_m * (1.0 - pk.size_deviation) < 3.0 * pk.pixel_size_m)
    p.fail("structure.particle_diameter_um",
           "the smallest particles would be under 3 pixels across",
           ">= 3 pixels / (1 - size_deviation)");
  if (s.specimen.width_m < 2 * pk.pixel_size_m || s.specimen.height_m < 2 * pk.pixel_size_m)
    p.fail("specimen.height_um", "the specimen is smaller than two pixels", ">= 2 * pixel_um");

  if (p.text("interface.kind") == "wide") {
    s.interface.kind = InterfaceKind::Wide;
    s.interface.profile = read_profile(p);
    s.interface.zone_placement = p.text("interface.zone_placement") == "outward"
                                     ? ZonePlacement::Outward
                                     : ZonePlacement::Dissolution;
    // Paper: the wide model needs w >= d; a thinner zone is a narrow interface.
    if (s.interface.profile->width_m() < pk.pixel_size_m)
      p.fail(
          p.text("interface.profile") == "table" ? "interface.profile_table" : "interface.width_um",
          "the zone (" + um(s.interface.profile->width_m()) + " um) is narrower than a pixel",
          ">= structure.pixel_um, or interface.kind = narrow");
  }

  auto& ml = s.modified_layer;
  ml.enabled = p.boolean("modified_layer.enabled");
  ml.dissolved_fraction = p.real("modified_layer.dissolved_fraction");
  ml.deposit_distance_m = p.real("modified_layer.deposit_distance_um") * 1e-6;
  const std::vector<double> sizes = p.real_list("modified_layer.secondary_size_um");
  if (sizes.size() > 2 || sizes.front() <= 0 || sizes.back() < sizes.front())
    p.fail("modified_layer.secondary_size_um",
           "expected 'min, max' with 0 < min <= max, or one value");
  ml.secondary_min_m = sizes.front() * 1e-6;
  ml.secondary_max_m = sizes.back() * 1e-6;
  if (p.has("modified_layer.depth_um")) ml.depth_m = p.real("modified_layer.depth_um") * 1e-6;
  ml.surface = p.text("modified_layer.surface") == "top" ? Surface::Top : Surface::Bottom;
  if (ml.enabled && ml.deposit_distance_m < 2.0 * pk.pixel_size_m)
    p.fail("modified_layer.deposit_distance_um", "leaves no binder pixel clear of the parent",
           ">= 2 * structure.pixel_um");

  auto& nano = s.nano;
  nano.content = p.real("nano.content");
  nano.profile = p.text("nano.profile") == "uniform" ? NanoProfile::Uniform : NanoProfile::Decay;
  nano.decay_depth_m = p.real("nano.decay_depth_um") * 1e-6;
  return s;
}

}  // namespace cermet::structure
