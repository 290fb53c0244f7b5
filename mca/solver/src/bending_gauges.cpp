#include "cermet/mca/bending_gauges.hpp"

#include <algorithm>
#include <cmath>

#include "cermet/mixture/pair_strength.hpp"

namespace cermet::mca {

std::vector<std::uint32_t> exposed_surface(const Model& m, bool top) {
  const auto& a = m.automata;
  const auto& p = m.pairs;
  // A lattice neighbour at ±60° or ±120° lies a row (√3/2·d) above or below; the left and right
  // neighbours lie in the same row.
  const double above = 0.25 * m.geometry().size_m;
  std::vector<std::uint8_t> covered(a.size(), 0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::uint32_t i = p.i[k], j = p.j[k];
    const double dy = a.ref_y[j] - a.ref_y[i];
    if (top ? dy > above : dy < -above) covered[i] = 1;
    if (top ? dy < -above : dy > above) covered[j] = 1;
  }
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!covered[i]) out.push_back(std::uint32_t(i));
  return out;
}

BeamDeflectionGauge::BeamDeflectionGauge(const Model& m, double x_mid_m, double span_m) {
  const auto& a = m.automata;
  if (a.size() == 0) return;
  const double d = m.geometry().size_m, row = m.geometry().row_spacing_m();
  double ymin = a.ref_y[0], ymax = a.ref_y[0];
  for (std::size_t i = 0; i < a.size(); ++i)
    ymin = std::min(ymin, a.ref_y[i]), ymax = std::max(ymax, a.ref_y[i]);
  const double y_mid = 0.5 * (ymin + ymax);
  // The row at mid-height (odd row count) or the two rows half a row spacing either side of it
  // (even count): their mean displacement is the neutral axis's.
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a.ref_y[i] - y_mid) > 0.75 * row) continue;
    const double x = a.ref_x[i];
    const auto id = std::uint32_t(i);
    if (std::abs(x - x_mid_m) <= d) mid_.push_back(id);
    if (std::abs(x - (x_mid_m - 0.5 * span_m)) <= d) left_.push_back(id);
    if (std::abs(x - (x_mid_m + 0.5 * span_m)) <= d) right_.push_back(id);
  }
}

double BeamDeflectionGauge::deflection_m(const Model& m) const {
  const auto mean_uy = [&](const std::vector<std::uint32_t>& ids) {
    double sum = 0;
    for (const std::uint32_t i : ids) sum += m.automata.uy[i];
    return ids.empty() ? 0.0 : sum / double(ids.size());
  };
  return 0.5 * (mean_uy(left_) + mean_uy(right_)) - mean_uy(mid_);
}

nlohmann::json PlasticWorkSplit::to_json() const {
  const double near = near_cylinders_J_per_m(), total = near + span_J_per_m;
  return {
      {"near_cylinders_J_per_m", near},
      {"near_mandrel_J_per_m", near_mandrel_J_per_m},
      {"near_supports_J_per_m", near_supports_J_per_m},
      {"span_J_per_m", span_J_per_m},
      {"mirror_of_near_mandrel_J_per_m", mirror_of_near_mandrel_J_per_m},
      {"near_cylinders_share", total > 0 ? nlohmann::json(near / total) : nlohmann::json(nullptr)}};
}

PlasticWorkSplit PlasticWorkGauge::measure(const Model& m) const {
  const auto& a = m.automata;
  PlasticWorkSplit s;
  const auto within = [&](const RigidCylinder& c, double x, double y) {
    const double reach = c.radius_m + distance_m_, dx = x - c.centre_x_m, dy = y - c.centre_y_m;
    return dx * dx + dy * dy <= reach * reach;
  };
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double x = a.ref_x[i] + a.ux[i], y = a.ref_y[i] + a.uy[i], w = a.plastic_work[i];
    bool mandrel = false, support = false;
    for (std::size_t c = 0; c < m.cylinders.size(); ++c)
      (c == mandrel_ ? mandrel : support) |= within(m.cylinders[c], x, y);
    if (mandrel) {
      s.near_mandrel_J_per_m += w;
    } else if (support) {
      s.near_supports_J_per_m += w;
    } else {
      s.span_J_per_m += w;
      if (mandrel_ < m.cylinders.size() && within(m.cylinders[mandrel_], x, 2.0 * y_mid_m_ - y))
        s.mirror_of_near_mandrel_J_per_m += w;
    }
  }
  return s;
}

void BreakTally::update(const Model& m, const std::vector<BreakEvent>& events) {
  const auto& a = m.automata;
  const auto& p = m.pairs;
  for (; seen_ < events.size(); ++seen_) {
    const BreakEvent& e = events[seen_];
    bonds_[std::size_t(e.cause)][std::min<std::size_t>(e.type, 3)]++;
    if (e.cause != BreakCause::UltimateStrain || e.failed_automaton >= a.size()) continue;
    const std::uint32_t id = e.failed_automaton;
    const auto at = std::lower_bound(failed_ids_.begin(), failed_ids_.end(), id);
    if (at != failed_ids_.end() && *at == id) continue;
    failed_ids_.insert(at, id);
    ++failed_;
    bool at_interface = false;
    for (std::uint32_t s = a.slot_begin[id]; s < a.slot_begin[id + 1]; ++s) {
      const auto t = mixture::PairType(p.type[a.slots[s] & kSlotIndexMask]);
      at_interface =
          at_interface || t == mixture::PairType::Interface || t == mixture::PairType::Transition;
    }
    failed_at_interface_ += at_interface;
  }
}

long BreakTally::total() const {
  long n = 0;
  for (const auto& by_type : bonds_)
    for (long c : by_type) n += c;
  return n;
}

long BreakTally::by_type(int t) const {
  return bonds_[0][std::size_t(t)] + bonds_[1][std::size_t(t)];
}

double BreakTally::interface_share() const {
  const long n = total();
  return n ? double(bonds(BreakCause::DruckerPrager, int(mixture::PairType::Interface))) / double(n)
           : 0.0;
}

double BreakTally::interface_share_all_causes() const {
  const long n = total();
  return n ? double(by_type(int(mixture::PairType::Interface))) / double(n) : 0.0;
}

nlohmann::json BreakTally::to_json() const {
  nlohmann::json j;
  for (const auto& [cause, name] : {std::pair{BreakCause::DruckerPrager, "drucker_prager"},
                                    std::pair{BreakCause::UltimateStrain, "ultimate_strain"}})
    for (int t = 0; t < mixture::kPairTypeCount; ++t)
      j[name][mixture::to_string(mixture::PairType(t))] = bonds(cause, t);
  return j;
}

std::optional<StraightLine> fit_straight_line(const std::vector<std::pair<double, double>>& xy) {
  if (xy.size() < 3) return std::nullopt;
  double sx = 0, sy = 0;
  for (const auto& [x, y] : xy) sx += x, sy += y;
  const double n = double(xy.size()), mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0, syy = 0;  // centred sums: no cancellation
  for (const auto& [x, y] : xy)
    sxx += (x - mx) * (x - mx), sxy += (x - mx) * (y - my), syy += (y - my) * (y - my);
  if (!(sxx > 0)) return std::nullopt;
  StraightLine f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  f.points = xy.size();
  double ss_res = 0;
  for (const auto& [x, y] : xy) {
    const double r = y - (f.slope * x + f.intercept);
    ss_res += r * r;
  }
  f.r_squared = syy > 0 ? 1.0 - ss_res / syy : 1.0;
  return f;
}

std::pair<double, double> largest_jump(const std::vector<std::pair<double, double>>& xy,
                                       double x_from, double x_to) {
  std::vector<std::pair<double, double>> in;
  for (const auto& p : xy)
    if (p.first >= x_from && p.first <= x_to) in.push_back(p);
  double worst = 0, at = x_from;
  for (std::size_t k = 1; k + 2 < in.size(); ++k) {
    const double before = in[k].second - in[k - 1].second;
    const double step = in[k + 1].second - in[k].second;
    const double after = in[k + 2].second - in[k + 1].second;
    const double jump = std::abs(step - 0.5 * (before + after));
    if (jump > worst) worst = jump, at = in[k].first;
  }
  return {worst, at};
}

}  // namespace cermet::mca
