#include "cermet/io/canvas.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"

namespace cermet::io {

namespace {

// ------------------------------------------------------------------------------- bitmap font --
// 5×7 glyphs, one byte per row from the top, bit 4 the leftmost column (HD44780-style shapes),
// plus the few Greek letters and symbols that captions of stress pictures need. g j p q y µ and
// the comma reach kGlyphDescent rows below the baseline, into the line spacing, so that they
// read as letters rather than as 9 or a small capital P.
struct Glyph {
  char32_t code;
  std::uint8_t rows[kGlyphHeight + kGlyphDescent];
};
constexpr Glyph kFont[] = {
    {' ', {0, 0, 0, 0, 0, 0, 0}},
    {'.', {0, 0, 0, 0, 0, 0x0C, 0x0C}},
    {',', {0, 0, 0, 0, 0, 0x0C, 0x0C, 0x04, 0x08}},
    {':', {0, 0x0C, 0x0C, 0, 0x0C, 0x0C, 0}},
    {';', {0, 0, 0x0C, 0x0C, 0, 0x0C, 0x0C, 0x04, 0x08}},
    {'=', {0, 0, 0x1F, 0, 0x1F, 0, 0}},
    {'-', {0, 0, 0, 0x1F, 0, 0, 0}},
    {'+', {0, 0x04, 0x04, 0x1F, 0x04, 0x04, 0}},
    {'/', {0, 0x01, 0x02, 0x04, 0x08, 0x10, 0}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'[', {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E}},
    {']', {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E}},
    {'<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}},
    {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {'_', {0, 0, 0, 0, 0, 0, 0x1F}},
    {'^', {0x04, 0x0A, 0x11, 0, 0, 0, 0}},
    {'*', {0, 0x04, 0x15, 0x0E, 0x15, 0x04, 0}},
    {'#', {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A}},
    {'!', {0x04, 0x04, 0x04, 0x04, 0x04, 0, 0x04}},
    {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0, 0x04}},
    {'|', {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'\'', {0x0C, 0x04, 0x08, 0, 0, 0, 0}},
    {'"', {0x0A, 0x0A, 0x0A, 0, 0, 0, 0}},
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
    {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
    {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
    {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
    {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
    {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
    {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
    {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'a', {0, 0, 0x0E, 0x01, 0x0F, 0x11, 0x0F}},
    {'b', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E}},
    {'c', {0, 0, 0x0E, 0x10, 0x10, 0x11, 0x0E}},
    {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
    {'e', {0, 0, 0x0E, 0x11, 0x1F, 0x10, 0x0E}},
    {'f', {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08}},
    {'g', {0, 0, 0x0F, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
    {'h', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'i', {0x04, 0, 0x0C, 0x04, 0x04, 0x04, 0x0E}},
    {'j', {0x02, 0, 0x06, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'k', {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}},
    {'l', {0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'m', {0, 0, 0x1A, 0x15, 0x15, 0x11, 0x11}},
    {'n', {0, 0, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'o', {0, 0, 0x0E, 0x11, 0x11, 0x11, 0x0E}},
    {'p', {0, 0, 0x1E, 0x11, 0x11, 0x11, 0x1E, 0x10, 0x10}},
    {'q', {0, 0, 0x0F, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x01}},
    {'r', {0, 0, 0x16, 0x19, 0x10, 0x10, 0x10}},
    {'s', {0, 0, 0x0E, 0x10, 0x0E, 0x01, 0x1E}},
    {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
    {'u', {0, 0, 0x11, 0x11, 0x11, 0x13, 0x0D}},
    {'v', {0, 0, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'w', {0, 0, 0x11, 0x11, 0x15, 0x15, 0x0A}},
    {'x', {0, 0, 0x11, 0x0A, 0x04, 0x0A, 0x11}},
    {'y', {0, 0, 0x11, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
    {'z', {0, 0, 0x1F, 0x02, 0x04, 0x08, 0x1F}},
    {U'\u00b5', {0, 0, 0x11, 0x11, 0x11, 0x13, 0x1D, 0x10, 0x10}},  // µ (micro sign)
    {U'\u03bc', {0, 0, 0x11, 0x11, 0x11, 0x13, 0x1D, 0x10, 0x10}},  // μ (Greek mu, same shape)
    {U'\u00d7', {0, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0}},              // ×
    {U'\u00b7', {0, 0, 0, 0x0C, 0x0C, 0, 0}},                       // ·
    {U'\u00b0', {0x0C, 0x12, 0x12, 0x0C, 0, 0, 0}},                 // °
    {U'\u2212', {0, 0, 0, 0x1F, 0, 0, 0}},                          // − (minus)
    {U'\u2013', {0, 0, 0, 0x1F, 0, 0, 0}},                          // – (en dash)
    {U'\u2026', {0, 0, 0, 0, 0, 0, 0x15}},                          // …
    {U'\u2265', {0x08, 0x04, 0x02, 0x04, 0x08, 0, 0x1F}},           // ≥
    {U'\u2264', {0x02, 0x04, 0x08, 0x04, 0x02, 0, 0x1F}},           // ≤
    {U'\u2248', {0, 0x08, 0x15, 0x02, 0x08, 0x15, 0x02}},           // ≈
    {U'\u03b1', {0, 0, 0x0D, 0x12, 0x12, 0x12, 0x0D}},              // α
    {U'\u03b5', {0, 0, 0x0E, 0x10, 0x0C, 0x10, 0x0E}},              // ε
    {U'\u03c3', {0, 0, 0x0F, 0x12, 0x11, 0x11, 0x0E}},              // σ
    {U'\u03c4', {0, 0, 0x1F, 0x04, 0x04, 0x05, 0x02}},              // τ
    {U'\u0394', {0x04, 0x04, 0x0A, 0x0A, 0x11, 0x11, 0x1F}},        // Δ
};

const Glyph* find_glyph(char32_t c) {
  for (const Glyph& g : kFont)
    if (g.code == c) return &g;
  return nullptr;  // unknown characters stay blank
}

/// UTF-8 → code points (one-, two- and three-byte sequences; longer ones are dropped).
std::u32string decode_utf8(const std::string& s) {
  std::u32string out;
  const auto cont = [&](std::size_t k) {
    return char32_t(static_cast<unsigned char>(s[k]) & 0x3F);
  };
  for (std::size_t k = 0; k < s.size(); ++k) {
    const unsigned char c = static_cast<unsigned char>(s[k]);
    if (c < 0x80) {
      out.push_back(c);
    } else if ((c & 0xE0) == 0xC0 && k + 1 < s.size()) {
      out.push_back(char32_t((c & 0x1F) << 6) | cont(k + 1));
      k += 1;
    } else if ((c & 0xF0) == 0xE0 && k + 2 < s.size()) {
      out.push_back(char32_t((c & 0x0F) << 12) | (cont(k + 1) << 6) | cont(k + 2));
      k += 2;
    }
  }
  return out;
}

std::uint8_t mix(std::uint8_t under, std::uint8_t over, double opacity) {
  return std::uint8_t(std::lround(under + (double(over) - under) * opacity));
}

}  // namespace

// ------------------------------------------------------------------------------------ canvas --

Canvas::Canvas(int width_px, int height_px, Rgb fill)
    : width_(std::max(0, width_px)),
      height_(std::max(0, height_px)),
      px_(std::size_t(width_) * std::size_t(height_), fill) {}

void Canvas::blend(int x, int y, Rgb c, double opacity) {
  if (!contains(x, y)) return;
  if (opacity >= 1.0) {
    px_[index(x, y)] = c;
    return;
  }
  Rgb& p = px_[index(x, y)];
  p = {mix(p.r, c.r, opacity), mix(p.g, c.g, opacity), mix(p.b, c.b, opacity)};
}

bool Canvas::is_grey() const {
  return std::all_of(px_.begin(), px_.end(), [](Rgb p) { return p.r == p.g && p.g == p.b; });
}

void Canvas::fill_rect(int x0, int y0, int w, int h, Rgb c) {
  for (int y = std::max(0, y0); y < std::min(height_, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(width_, x0 + w); ++x) px_[index(x, y)] = c;
}

void Canvas::frame_rect(int x0, int y0, int w, int h, Rgb c) {
  for (int x = x0; x < x0 + w; ++x) put(x, y0, c), put(x, y0 + h - 1, c);
  for (int y = y0; y < y0 + h; ++y) put(x0, y, c), put(x0 + w - 1, y, c);
}

void Canvas::fill_convex_polygon(const std::vector<PixelPoint>& p, Rgb c, double opacity) {
  const std::size_t n = p.size();
  if (n < 3) return;
  double xmin = p[0].x, xmax = p[0].x, ymin = p[0].y, ymax = p[0].y;
  double area2 = 0;  // twice the signed area: its sign is the orientation
  for (std::size_t k = 0; k < n; ++k) {
    const PixelPoint& a = p[k];
    const PixelPoint& b = p[(k + 1) % n];
    xmin = std::min(xmin, a.x), xmax = std::max(xmax, a.x);
    ymin = std::min(ymin, a.y), ymax = std::max(ymax, a.y);
    area2 += a.x * b.y - b.x * a.y;
  }
  if (area2 == 0) return;
  const double sign = area2 > 0 ? 1.0 : -1.0;
  // Pixels whose centres (x + 0.5, y + 0.5) can lie inside the bounding box.
  const int x0 = std::max(0, int(std::ceil(xmin - 0.5))),
            x1 = std::min(width_ - 1, int(std::floor(xmax - 0.5)));
  const int y0 = std::max(0, int(std::ceil(ymin - 0.5))),
            y1 = std::min(height_ - 1, int(std::floor(ymax - 0.5)));
  for (int y = y0; y <= y1; ++y) {
    const double cy = y + 0.5;
    for (int x = x0; x <= x1; ++x) {
      const double cx = x + 0.5;
      bool inside = true;
      for (std::size_t k = 0; k < n && inside; ++k) {
        const PixelPoint& a = p[k];
        const PixelPoint& b = p[(k + 1) % n];
        inside = sign * ((b.x - a.x) * (cy - a.y) - (b.y - a.y) * (cx - a.x)) >= 0;
      }
      if (inside) blend(x, y, c, opacity);
    }
  }
}

void Canvas::fill_disk(PixelPoint o, double r, Rgb c, double opacity) {
  const int x0 = std::max(0, int(std::ceil(o.x - r - 0.5))),
            x1 = std::min(width_ - 1, int(std::floor(o.x + r - 0.5)));
  const int y0 = std::max(0, int(std::ceil(o.y - r - 0.5))),
            y1 = std::min(height_ - 1, int(std::floor(o.y + r - 0.5)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - o.x, dy = y + 0.5 - o.y;
      if (dx * dx + dy * dy <= r * r) blend(x, y, c, opacity);
    }
}

void Canvas::fill_segment(PixelPoint a, PixelPoint b, double width_px, Rgb c, double opacity) {
  const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
  const double h = 0.5 * width_px;
  if (len < 1e-12) {
    fill_disk(a, h, c, opacity);
    return;
  }
  const double ux = dx / len * h, uy = dy / len * h;  // along, half width
  const double nx = -uy, ny = ux;                     // across, half width
  fill_convex_polygon({{a.x - ux + nx, a.y - uy + ny},
                       {b.x + ux + nx, b.y + uy + ny},
                       {b.x + ux - nx, b.y + uy - ny},
                       {a.x - ux - nx, a.y - uy - ny}},
                      c, opacity);
}

void Canvas::text(int x, int y, const std::string& text, int scale, Rgb ink) {
  for (char32_t c : decode_utf8(text)) {
    if (const Glyph* g = find_glyph(c))
      for (int r = 0; r < kGlyphHeight + kGlyphDescent; ++r)
        for (int col = 0; col < kGlyphWidth; ++col)
          if (g->rows[r] & (0x10 >> col))
            fill_rect(x + col * scale, y + r * scale, scale, scale, ink);
    x += kGlyphAdvance * scale;
  }
}

void Canvas::paste(const Canvas& s, int x0, int y0) {
  for (int y = std::max(0, -y0); y < s.height_ && y + y0 < height_; ++y)
    for (int x = std::max(0, -x0); x < s.width_ && x + x0 < width_; ++x)
      px_[index(x + x0, y + y0)] = s.px_[s.index(x, y)];
}

Canvas Canvas::downsampled(int f) const {
  f = std::max(1, f);
  Canvas out((width_ + f - 1) / f, (height_ + f - 1) / f, kWhite);
  for (int y = 0; y < out.height_; ++y)
    for (int x = 0; x < out.width_; ++x) {
      int r = 0, g = 0, b = 0, n = 0;
      for (int by = y * f; by < std::min(height_, (y + 1) * f); ++by)
        for (int bx = x * f; bx < std::min(width_, (x + 1) * f); ++bx, ++n) {
          const Rgb p = px_[index(bx, by)];
          r += p.r, g += p.g, b += p.b;
        }
      out.px_[out.index(x, y)] = {std::uint8_t((r + n / 2) / n), std::uint8_t((g + n / 2) / n),
                                  std::uint8_t((b + n / 2) / n)};
    }
  return out;
}

int text_width(const std::string& text, int scale) {
  return int(decode_utf8(text).size()) * kGlyphAdvance * scale;
}

std::vector<std::string> wrap_text(const std::string& text, int width_px, int scale) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    const std::string joined = line.empty() ? word : line + " " + word;
    if (!line.empty() && text_width(joined, scale) > width_px) {
      lines.push_back(line);
      line = word;
    } else {
      line = joined;
    }
    start = end + 1;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

// ------------------------------------------------------------------------------------ legend --

LegendEntry flat_entry(const std::string& label, Rgb c, const TextLayout& layout) {
  return {label, std::vector<Rgb>(std::size_t(layout.swatch_width()), c)};
}

Legend::Legend(std::vector<LegendEntry> entries, int width_px, TextLayout layout)
    : entries_(std::move(entries)), layout_(layout) {
  const int margin = layout.margin();
  int x = margin, line = 0;
  for (const auto& e : entries_) {
    const int w =
        layout.swatch_width() + layout.gap() + text_width(e.label, layout.scale) + 3 * margin;
    if (x > margin && x + w > width_px) x = margin, ++line;
    places_.push_back({x, line});
    x += w;
  }
  lines_ = entries_.empty() ? 0 : line + 1;
}

void Legend::draw(Canvas& canvas, int top_y) const {
  const int sw = layout_.swatch_width(), sh = layout_.swatch_height();
  for (std::size_t e = 0; e < entries_.size(); ++e) {
    const int ly = top_y + layout_.line_height() * places_[e].line;
    const int lx = places_[e].x;
    const auto& cols = entries_[e].swatch_columns;
    for (int sx = 0; sx < sw && sx < int(cols.size()); ++sx)
      canvas.fill_rect(lx + sx, ly, 1, sh, cols[sx]);
    canvas.frame_rect(lx, ly, sw, sh, kBlack);
    canvas.text(lx + sw + layout_.gap(), ly, entries_[e].label, layout_.scale);
  }
}

// -------------------------------------------------------------------------------- colour map --

/// Viridis (van der Walt & Smith, matplotlib), sampled at 9 evenly spaced points; linear
/// interpolation between them stays within a few levels of the full table and keeps its
/// monotonic lightness.
Rgb viridis(double t) {
  static constexpr std::array<std::array<double, 3>, 9> kStops{{{68, 1, 84},
                                                                {71, 45, 123},
                                                                {59, 82, 139},
                                                                {44, 114, 142},
                                                                {33, 145, 140},
                                                                {40, 174, 128},
                                                                {94, 201, 98},
                                                                {173, 220, 48},
                                                                {253, 231, 37}}};
  const double s = std::clamp(t, 0.0, 1.0) * (kStops.size() - 1);
  const std::size_t lo = std::min(kStops.size() - 2, std::size_t(s));
  const double w = s - double(lo);
  const auto ch = [&](int c) {
    return std::uint8_t(std::lround(kStops[lo][c] + (kStops[lo + 1][c] - kStops[lo][c]) * w));
  };
  return {ch(0), ch(1), ch(2)};
}

// ----------------------------------------------------------------------- numbers, scale bar --

std::string format_number(double v, int significant_digits) {
  std::ostringstream os;
  os.precision(significant_digits);
  os << v;
  return os.str();
}

double nice_number_above(double limit) {
  for (double decade = 1e-6; decade < 1e12; decade *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (m * decade >= limit) return m * decade;
  return limit;
}

double nice_number_below(double limit) {
  double best = 0;
  for (double decade = 1e-3; decade <= 1e6; decade *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (m * decade <= limit) best = m * decade;
  return best;
}

int draw_scale_bar(Canvas& canvas, int right_x, int top_y, double px_per_um, double max_length_um,
                   const TextLayout& layout) {
  const int scale = layout.scale;
  const double bar_um = nice_number_below(max_length_um);
  const int bar_px = std::max(1, int(std::lround(bar_um * px_per_um)));
  const std::string label = format_number(bar_um, 3) + " \u00b5m";
  const int bar_x = right_x - bar_px;
  const int label_x = bar_x - layout.gap() - text_width(label, scale);
  // The bar sits at the glyphs' mid-height, three dots thick.
  canvas.fill_rect(bar_x, top_y + 2 * scale, bar_px, 3 * scale, kBlack);
  canvas.text(label_x, top_y, label, scale);
  return label_x;
}

// ------------------------------------------------------------------------------------- files --

void write_png(const Canvas& canvas, const std::filesystem::path& file) {
  std::unique_ptr<FILE, int (*)(FILE*)> fp(std::fopen(file.c_str(), "wb"), &std::fclose);
  if (!fp) throw OutputError(output_message(file, "the picture"));
  // Grey pictures stay 8-bit grey: a third of the size, and what grey-scale readers expect.
  const bool grey = canvas.is_grey();
  const int channels = grey ? 1 : 3;
  std::vector<png_byte> row(std::size_t(canvas.width()) * channels);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("PNG: out of memory");
  }
  // libpng reports errors by longjmp; nothing with a destructor is created between here and the
  // end (the row buffer and the file exist before).
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw OutputError(output_message(file, "the picture"));
  }
  png_init_io(png, fp.get());
  png_set_IHDR(png, info, png_uint_32(canvas.width()), png_uint_32(canvas.height()), 8,
               grey ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < canvas.height(); ++y) {
    for (int x = 0; x < canvas.width(); ++x) {
      const Rgb p = canvas.at(x, y);
      if (grey) {
        row[std::size_t(x)] = p.r;
      } else {
        row[std::size_t(x) * 3] = p.r;
        row[std::size_t(x) * 3 + 1] = p.g;
        row[std::size_t(x) * 3 + 2] = p.b;
      }
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  // The last block is still in stdio's buffer: a full disk shows only when it is flushed.
  if (std::fflush(fp.get()) != 0 || std::ferror(fp.get()))
    throw OutputError(output_message(file, "the picture"));
}

Canvas read_png(const std::filesystem::path& file) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, file.c_str()))
    throw InputError(input_message(file.string(), "png", image.message, "a readable PNG file"));
  image.format = PNG_FORMAT_RGB;
  std::vector<png_byte> buffer(PNG_IMAGE_SIZE(image));
  const png_color white{255, 255, 255};
  if (!png_image_finish_read(&image, &white, buffer.data(), 0, nullptr)) {
    const std::string why = image.message;
    png_image_free(&image);
    throw InputError(input_message(file.string(), "png", why, "a readable PNG file"));
  }
  Canvas out(int(image.width), int(image.height), kWhite);
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) {
      const png_byte* p = buffer.data() + (std::size_t(y) * image.width + x) * 3;
      out.put(x, y, {p[0], p[1], p[2]});
    }
  return out;
}

}  // namespace cermet::io
