// A phase map as a picture in the seed paper's style (Figs. 2–4): TiC black, binder light grey,
// transition zone in grey shades by c, nano-hardened binder darker, voids white; below the map a
// white strip with a caption, a scale bar and a legend (drawn with io::Canvas, which needs nothing
// beyond libpng).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cermet/io/canvas.hpp"
#include "cermet/mixture/area_fractions.hpp"
#include "cermet/mixture/phase_map_io.hpp"

namespace cermet::mixture {

namespace {

// Grey levels of the picture. Transition pixels run from the (nano-darkened) binder grey at c = 0
// to kTransitionDarkest at c = 1, which stays lighter than TiC so that a graded zone never reads as
// particle.
constexpr double kBinderGrey = 205;
constexpr double kNanoDarkening = 70;  // binder grey falls by this much at n = 1
constexpr double kTransitionDarkest = 60;
constexpr std::uint8_t kTiCGrey = 0;
constexpr std::uint8_t kSecondaryGrey = 30;
constexpr std::uint8_t kVoidGrey = 255;
constexpr std::uint8_t kPaper = 255;  // legend strip background

}  // namespace

std::uint8_t phase_map_grey(Phase phase, double c, double n) {
  const double binder = kBinderGrey - kNanoDarkening * std::clamp(n, 0.0, 1.0);
  switch (phase) {
    case Phase::TiC:
      return kTiCGrey;
    case Phase::TiCSecondary:
      return kSecondaryGrey;
    case Phase::Void:
      return kVoidGrey;
    case Phase::Binder:
      return std::uint8_t(std::lround(binder));
    case Phase::Transition:
      return std::uint8_t(std::lround(kTransitionDarkest + (binder - kTransitionDarkest) *
                                                               (1.0 - std::clamp(c, 0.0, 1.0))));
  }
  return kVoidGrey;
}

void write_phase_map_png(const PhaseMap& map, const std::filesystem::path& file, int max_width_px) {
  map.validate(file.string());
  // Integer magnification or reduction keeps pixel edges crisp (no resampling blur).
  constexpr int kMinWidthPx = 640;
  const int shrink = std::max(1, (map.nx + max_width_px - 1) / std::max(1, max_width_px));
  const int grow = shrink > 1 ? 1 : std::max(1, kMinWidthPx / map.nx);
  const int map_w = grow > 1 ? map.nx * grow : (map.nx + shrink - 1) / shrink;
  const int map_h = grow > 1 ? map.ny * grow : (map.ny + shrink - 1) / shrink;

  // Which phases occur decides the legend; the darkest nano shade is shown when n varies.
  const std::vector<std::size_t> counts = map.phase_counts();
  float n_max = 0;
  for (std::size_t k = 0; k < map.size(); ++k)
    if (map.phase[k] == std::uint8_t(Phase::Binder)) n_max = std::max(n_max, map.nano_fraction[k]);

  const io::TextLayout layout{map_w >= 1000 ? 2 : 1};  // font dot size
  const int scale = layout.scale, margin = layout.margin(), line_h = layout.line_height();
  const int swatch_w = layout.swatch_width();
  const auto flat = [&](const std::string& label, std::uint8_t g) {
    return io::flat_entry(label, io::Rgb::grey(g), layout);
  };

  // Every phase entry carries its share of the solid area (area_fractions.hpp): what a zone does
  // to the binder is read off the picture, not only off summary.json.
  const AreaFractions fractions = area_fractions(map);
  const std::size_t solid = map.size() - counts[int(Phase::Void)];
  const auto percent = [&](double share) { return io::format_number(share * 100.0, 3) + " %"; };
  const auto share = [&](Phase p) { return solid ? double(counts[int(p)]) / double(solid) : 0.0; };
  std::vector<io::LegendEntry> entries;
  if (counts[int(Phase::TiC)])
    entries.push_back(flat("TiC " + percent(share(Phase::TiC)), kTiCGrey));
  if (counts[int(Phase::TiCSecondary)])
    entries.push_back(flat("secondary TiC " + percent(share(Phase::TiCSecondary)), kSecondaryGrey));
  if (counts[int(Phase::Transition)]) {
    std::vector<io::Rgb> ramp(static_cast<std::size_t>(swatch_w));
    for (int x = 0; x < swatch_w; ++x)
      ramp[std::size_t(x)] =
          io::Rgb::grey(phase_map_grey(Phase::Transition, 1.0 - double(x) / (swatch_w - 1), 0.0));
    entries.push_back({"transition c = 1 ... 0, " + percent(fractions.transition), ramp});
  }
  if (counts[int(Phase::Binder)])
    entries.push_back(flat("pure NiCr binder " + percent(fractions.pure_binder),
                           phase_map_grey(Phase::Binder, 0, 0)));
  if (n_max > 0)
    entries.push_back(flat("binder with nano TiC, n = " + io::format_number(n_max, 2),
                           phase_map_grey(Phase::Binder, 0, n_max)));
  if (counts[int(Phase::Void)])
    entries.push_back(flat("void " + percent(fractions.void_fraction), kVoidGrey));
  const io::Legend legend(std::move(entries), map_w, layout);

  // Strip: caption and scale bar on the first line, the legend below.
  const int strip_h = margin + line_h * (1 + legend.lines()) + margin;
  io::Canvas canvas(map_w, map_h + strip_h, io::Rgb::grey(kPaper));

  // The map, top row of the picture = top row of the specimen (y up in the map).
  for (int py = 0; py < map_h; ++py) {
    for (int px = 0; px < map_w; ++px) {
      std::uint8_t g;
      if (grow > 1) {
        const std::size_t k = map.index(px / grow, map.ny - 1 - py / grow);
        g = phase_map_grey(Phase(map.phase[k]), map.tic_fraction[k], map.nano_fraction[k]);
      } else {
        // Box average of the phase greys over the shrink × shrink block (clipped at the far
        // edges): the map's own values, not a resampled picture.
        int sum = 0, n = 0;
        for (int by = 0; by < shrink; ++by) {
          const int iy = map.ny - 1 - (py * shrink + by);
          if (iy < 0) break;
          for (int bx = 0; bx < shrink && px * shrink + bx < map.nx; ++bx, ++n) {
            const std::size_t k = map.index(px * shrink + bx, iy);
            sum += phase_map_grey(Phase(map.phase[k]), map.tic_fraction[k], map.nano_fraction[k]);
          }
        }
        g = std::uint8_t(n ? (sum + n / 2) / n : kPaper);
      }
      canvas.put(px, py, io::Rgb::grey(g));
    }
  }

  // Caption and scale bar.
  const double width_um = map.width_m() * 1e6, height_um = map.height_m() * 1e6;
  const int y0 = map_h + margin;
  // TiC particles (mesoparticles and secondaries) and, with zones, all TiC counted by Σc.
  const std::string extent =
      io::format_number(width_um, 4) + " \u00d7 " + io::format_number(height_um, 4) + " \u00b5m";
  std::string caption = extent + ", pixel " + io::format_number(map.pixel_size_m * 1e6, 3) +
                        " \u00b5m, TiC particles " + percent(fractions.tic_particles);
  if (counts[int(Phase::Transition)])
    caption += ", TiC equivalent " + percent(fractions.tic_equivalent);
  const int label_x =
      io::draw_scale_bar(canvas, map_w - margin, y0, map_w / width_um, width_um / 6.0, layout);
  if (margin + io::text_width(caption, scale) + 2 * margin >
      label_x)  // narrow picture: extent only
    caption = extent;
  canvas.text(margin, y0, caption, scale);

  legend.draw(canvas, y0 + line_h);
  io::write_png(canvas, file);
}

}  // namespace cermet::mixture
