#include "cermet/mca/model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <tuple>

#include "cermet/io/errors.hpp"

namespace cermet::mca {

HexLattice HexLattice::fill_rectangle(double width_m, double height_m, double size_m) {
  HexLattice l;
  l.geometry.size_m = size_m;
  const double d = size_m, rs = l.geometry.row_spacing_m();
  // Each row occupies a strip of height (√3/2)·d (area per automaton / d), each automaton d along
  // x.
  l.rows = std::max(1, int(std::floor(height_m / rs + 1e-9)));
  l.columns = std::max(1, int(std::floor(width_m / d + 1e-9)));
  l.x0_m = 0.5 * (width_m - l.columns * d) + 0.5 * d;
  l.y0_m = 0.5 * (height_m - l.rows * rs) + 0.5 * rs;
  // Shifted rows keep their automata inside [0, W].
  l.odd_columns =
      (l.x0_m + (l.columns - 0.5) * d + 0.5 * d <= width_m + 1e-9 * d) ? l.columns : l.columns - 1;
  return l;
}

double Model::max_sound_speed_m_per_s() const {
  double c = 0;
  for (const auto& m : materials) c = std::max(c, m.sound_speed_m_per_s);
  return c;
}

std::size_t Model::memory_bytes() const {
  std::size_t b = 0;
  const auto add = [&](const auto& v) { b += v.capacity() * sizeof(v[0]); };
  automata.for_each_field([&](const char*, const auto& v, auto) { add(v); });
  add(automata.slot_begin);
  add(automata.slots);
  pairs.for_each_field([&](const char*, const auto& v, auto) { add(v); });
  contacts.for_each_field([&](const char*, const auto& v) { add(v); });
  return b;
}

mixture::PhaseMap homogeneous_map(const scene::Specimen& s, double pixel_size_m,
                                  mixture::Phase phase, double c) {
  const int nx = std::max(1, int(std::ceil(s.width_m / pixel_size_m - 1e-9)));
  const int ny = std::max(1, int(std::ceil(s.height_m / pixel_size_m - 1e-9)));
  mixture::PhaseMap m(nx, ny, pixel_size_m);
  std::fill(m.phase.begin(), m.phase.end(), static_cast<std::uint8_t>(phase));
  std::fill(m.tic_fraction.begin(), m.tic_fraction.end(), float(c));
  m.generator = {{"kind", "homogeneous"}, {"phase", mixture::to_string(phase)}};
  return m;
}

Model build_model(const mixture::PhaseMap& map, const mixture::MaterialLaw& law,
                  const scene::Specimen& specimen, const ModelOptions& opt) {
  const double d = opt.automaton_size_m;
  if (!(d > 0))
    throw io::InputError(
        io::input_message("scene", "mca.automaton_size_um", "not positive", "> 0"));
  const double W = opt.width_m > 0 ? opt.width_m : specimen.width_m;
  const double H = opt.height_m > 0 ? opt.height_m : specimen.height_m;
  if (map.width_m() < W - map.pixel_size_m || map.height_m() < H - map.pixel_size_m)
    throw io::InputError(io::input_message(
        "phase map", "mca.phase_map",
        "the map (" + std::to_string(map.width_m() * 1e6) + " x " +
            std::to_string(map.height_m() * 1e6) + " um) does not cover the specimen",
        "a map at least " + std::to_string(W * 1e6) + " x " + std::to_string(H * 1e6) + " um"));
  if (d < 2.0 * std::sqrt(3.0) / 3.0 * map.pixel_size_m * 0.5)
    throw io::InputError(io::input_message(
        "scene", "mca.automaton_size_um", "automata smaller than the map pixels", ">= pixel size"));

  Model model;
  model.plane = specimen.plane;
  model.lattice = HexLattice::fill_rectangle(W, H, d);
  const HexLattice& lat = model.lattice;
  const HexGeometry& g = lat.geometry;

  // Lattice sites → automata (void sites get none); ids in row-major order.
  std::vector<std::int64_t> site_id(std::size_t(lat.rows) * lat.columns, -1);
  struct Site {
    int row, col;
    std::size_t pixel;
  };
  std::vector<Site> sites;
  for (int r = 0; r < lat.rows; ++r)
    for (int c = 0; c < lat.columns_in_row(r); ++c) {
      const std::size_t k = map.index_at_point(lat.x_m(r, c), lat.y_m(r));
      if (static_cast<mixture::Phase>(map.phase[k]) == mixture::Phase::Void) continue;
      site_id[std::size_t(r) * lat.columns + c] = std::int64_t(sites.size());
      sites.push_back({r, c, k});
    }
  const std::size_t n = sites.size();
  if (n == 0)
    throw io::InputError(io::input_message("phase map", "mca.phase_map", "no solid automata",
                                           "a map with solid phases"));

  // Materials: one table entry per distinct (phase, c, n) of the map, found through the same
  // MaterialLaw::at the FE module calls at its quadrature points.
  std::map<std::tuple<std::uint8_t, float, float>, std::uint16_t> table_index;
  AutomatonArrays& a = model.automata;
  a.resize(n);
  const double area = g.area_m2();
  for (std::size_t id = 0; id < n; ++id) {
    const Site& s = sites[id];
    const auto key =
        std::make_tuple(map.phase[s.pixel], map.tic_fraction[s.pixel], map.nano_fraction[s.pixel]);
    auto it = table_index.find(key);
    if (it == table_index.end()) {
      if (model.materials.size() >= 65535)
        throw io::InputError(io::input_message("phase map", "tic_fraction",
                                               "more than 65535 distinct materials",
                                               "quantise the transition profile"));
      const auto m = law.at_pixel(map, s.pixel);
      const double c = std::get<0>(key) == std::uint8_t(mixture::Phase::TiC) ||
                               std::get<0>(key) == std::uint8_t(mixture::Phase::TiCSecondary)
                           ? 1.0
                           : double(std::get<1>(key));
      model.materials.push_back(make_kernel_material(*m, specimen.plane, c));
      model.source_materials.push_back(*m);
      it = table_index.emplace(key, std::uint16_t(model.materials.size() - 1)).first;
    }
    const KernelMaterial& km = model.materials[it->second];
    a.material[id] = it->second;
    a.ref_x[id] = lat.x_m(s.row, s.col);
    a.ref_y[id] = lat.y_m(s.row);
    a.mass[id] = km.density_kg_per_m3 * area;  // per unit thickness (b = 1 m)
    a.inv_mass[id] = 1.0 / a.mass[id];
    a.inv_inertia[id] = 1.0 / (a.mass[id] * g.inertia_per_mass_m2());
    a.phase[id] = map.phase[s.pixel];
    a.tic_fraction[id] = float(km.tic_fraction);
    a.particle[id] = map.particle_id[s.pixel];
  }

  // Lattice neighbours with j > i: right, and the two in the row above (odd rows are shifted
  // by +d/2). Direction-major within each row (docs/theory/kernel-layout.md §1): the row's right
  // pairs, then its up-left pairs, then its up-right pairs, each in increasing i. Where no site
  // is void, consecutive pairs of a block have consecutive i and consecutive j, so the pair
  // loops read both automata with unit stride.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> links;
  links.reserve(3 * n);
  const auto id_at = [&](int r, int c) -> std::int64_t {
    if (r < 0 || r >= lat.rows || c < 0 || c >= lat.columns_in_row(r)) return -1;
    return site_id[std::size_t(r) * lat.columns + c];
  };
  for (std::size_t row_first = 0; row_first < n;) {
    const int r = sites[row_first].row;
    std::size_t row_end = row_first;
    while (row_end < n && sites[row_end].row == r) ++row_end;
    const bool odd = r & 1;
    for (int direction = 0; direction < 3; ++direction)
      for (std::size_t id = row_first; id < row_end; ++id) {
        const int c = sites[id].col;
        const std::int64_t j = direction == 0   ? id_at(r, c + 1)
                               : direction == 1 ? id_at(r + 1, odd ? c : c - 1)
                                                : id_at(r + 1, odd ? c + 1 : c);
        if (j >= 0) links.emplace_back(std::uint32_t(id), std::uint32_t(j));
      }
    row_first = row_end;
  }
  PairArrays& p = model.pairs;
  p.resize(links.size());
  for (std::size_t k = 0; k < links.size(); ++k) {
    const auto [i, j] = links[k];
    p.i[k] = i;
    p.j[k] = j;
    p.q_i[k] = p.q_j[k] = g.half_size_m();
    const double dx = a.ref_x[j] - a.ref_x[i], dy = a.ref_y[j] - a.ref_y[i];
    const double r = std::hypot(dx, dy);
    p.nx[k] = dx / r;
    p.ny[k] = dy / r;
    const double ci = a.tic_fraction[i], cj = a.tic_fraction[j];
    const auto strength = law.bond(ci, cj, model.source_materials[a.material[i]],
                                   model.source_materials[a.material[j]]);
    p.compressive_strength_Pa[k] = strength.compressive_strength_Pa;
    p.compression_tension_ratio[k] = strength.strength_ratio;
    p.type[k] = static_cast<std::uint8_t>(mixture::classify_pair(ci, cj));
    p.state[k] = static_cast<std::uint8_t>(PairState::Linked);
  }

  // Slots (CSR): each automaton's pairs in increasing order of the other automaton's id, so
  // that every gather over an automaton's faces sums in the same order whatever the pair
  // storage order (docs/theory/kernel-layout.md §2).
  a.slot_begin.assign(n + 1, 0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    a.slot_begin[p.i[k] + 1]++;
    a.slot_begin[p.j[k] + 1]++;
  }
  for (std::size_t id = 0; id < n; ++id) a.slot_begin[id + 1] += a.slot_begin[id];
  a.slots.assign(a.slot_begin[n], 0);
  std::vector<std::uint32_t> fill(a.slot_begin.begin(), a.slot_begin.end() - 1);
  for (std::size_t k = 0; k < p.size(); ++k) {
    a.slots[fill[p.i[k]]++] = std::uint32_t(k);
    a.slots[fill[p.j[k]]++] = std::uint32_t(k) | kSlotIsJ;
  }
  for (std::size_t id = 0; id < n; ++id) {
    const auto other = [&](std::uint32_t slot) {
      const std::uint32_t k = slot & kSlotIndexMask;
      return (slot & kSlotIsJ) ? p.i[k] : p.j[k];
    };
    std::sort(a.slots.begin() + a.slot_begin[id], a.slots.begin() + a.slot_begin[id + 1],
              [&](std::uint32_t x, std::uint32_t y) { return other(x) < other(y); });
  }
  model.phase_map = map;
  return model;
}

}  // namespace cermet::mca
