#pragma once
// A small RGB raster for the pictures the programs write (phase maps, crack patterns, stress
// maps): filled shapes in sub-pixel coordinates, text in a built-in 5×7 bitmap font, legends,
// a scale bar, and PNG files through libpng. Nothing beyond libpng is needed, so every program
// can draw a picture a person reads without a plotting stack.
//
// Coordinates are pixels with row 0 at the top (image order); pixel (x, y) covers
// [x, x + 1) × [y, y + 1), so its centre is (x + 0.5, y + 0.5) and a shape covers a pixel when it
// contains that centre.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cermet::io {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  static constexpr Rgb grey(std::uint8_t level) { return {level, level, level}; }
  friend constexpr bool operator==(Rgb x, Rgb y) { return x.r == y.r && x.g == y.g && x.b == y.b; }
  friend constexpr bool operator!=(Rgb x, Rgb y) { return !(x == y); }
};
inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kWhite{255, 255, 255};

/// A point in pixel coordinates (sub-pixel precision).
struct PixelPoint {
  double x = 0, y = 0;
};

// The bitmap font: 5×7 dots per glyph above the baseline, 2 more for descenders, 6 dots of
// advance (one column of spacing).
inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kGlyphDescent = 2, kGlyphAdvance = 6;

class Canvas {
 public:
  Canvas(int width_px, int height_px, Rgb fill);

  int width() const { return width_; }
  int height() const { return height_; }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  /// Pixel (x, y); must be inside.
  Rgb at(int x, int y) const { return px_[index(x, y)]; }
  /// Writes (x, y); pixels outside are ignored so that shapes may cross the edges.
  void put(int x, int y, Rgb c) {
    if (contains(x, y)) px_[index(x, y)] = c;
  }
  /// Mixes c over (x, y) with the given opacity (0 … 1).
  void blend(int x, int y, Rgb c, double opacity);
  /// True when every pixel is grey (r = g = b): such pictures are written as 8-bit grey PNG.
  bool is_grey() const;

  void fill_rect(int x0, int y0, int w, int h, Rgb c);
  void frame_rect(int x0, int y0, int w, int h, Rgb c);
  /// Pixels whose centres lie inside the convex polygon (either orientation).
  void fill_convex_polygon(const std::vector<PixelPoint>& corners, Rgb c, double opacity = 1.0);
  void fill_disk(PixelPoint centre, double radius_px, Rgb c, double opacity = 1.0);
  /// A straight stroke of the given width with square ends (a disk if the ends coincide).
  void fill_segment(PixelPoint a, PixelPoint b, double width_px, Rgb c, double opacity = 1.0);

  /// Draws `text` (UTF-8) with its top-left corner at (x, y), each font dot `scale` pixels wide.
  /// Characters outside the font advance but stay blank.
  void text(int x, int y, const std::string& text, int scale, Rgb ink = kBlack);

  /// Copies `source` with its top-left corner at (x, y) (clipped).
  void paste(const Canvas& source, int x, int y);
  /// Box average over factor × factor blocks (partial blocks at the far edges averaged over what
  /// they hold), rounded to nearest: the way to anti-alias a picture drawn at factor × size.
  Canvas downsampled(int factor) const;

 private:
  std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(width_) + x; }
  int width_ = 0, height_ = 0;
  std::vector<Rgb> px_;
};

/// Width in pixels of `text` drawn at `scale`.
int text_width(const std::string& text, int scale);
/// Splits `text` at spaces into lines no wider than `width_px` at `scale` (a word wider than
/// that stands on a line of its own).
std::vector<std::string> wrap_text(const std::string& text, int width_px, int scale);

/// Sizes of the text furniture of a picture (margins, lines, legend swatches) for a font scale,
/// so that every picture's strip looks the same.
struct TextLayout {
  int scale = 1;
  int margin() const { return 6 * scale; }
  int line_height() const { return (kGlyphHeight + 5) * scale; }
  int swatch_width() const { return 18 * scale; }
  int swatch_height() const { return kGlyphHeight * scale; }
  int gap() const { return 4 * scale; }  ///< between a swatch (or bar) and its label
};

/// One legend entry: a framed swatch and its label.
struct LegendEntry {
  std::string label;
  std::vector<Rgb> swatch_columns;  ///< one colour per swatch column (a ramp, or all the same)
};
/// A swatch of one colour, as wide as the layout's swatches.
LegendEntry flat_entry(const std::string& label, Rgb c, const TextLayout& layout);

/// Legend entries laid out left to right in lines that fit `width_px` (starting at the margin).
class Legend {
 public:
  Legend(std::vector<LegendEntry> entries, int width_px, TextLayout layout);
  int lines() const { return lines_; }
  /// Draws the entries, the first line's top at `top_y`.
  void draw(Canvas& canvas, int top_y) const;

 private:
  struct Place {
    int x, line;
  };
  std::vector<LegendEntry> entries_;
  std::vector<Place> places_;
  TextLayout layout_;
  int lines_ = 0;
};

/// Viridis, the perceptually uniform colour map of matplotlib (van der Walt & Smith), at
/// t ∈ [0, 1] (clamped): dark blue-violet at 0, yellow at 1, lightness rising monotonically.
Rgb viridis(double t);

/// Shortest text of v with at most `significant_digits` digits (stream default format).
std::string format_number(double v, int significant_digits);
/// The largest 1-2-5 number (×10^k) not above `limit` (0 if limit < 1e-3).
double nice_number_below(double limit);
/// The smallest 1-2-5 number (×10^k, from 1e-6) not below `limit`: a step for axis ticks.
double nice_number_above(double limit);

/// "[label] [bar]" ending at `right_x`, text top at `top_y`: a bar of the largest 1-2-5 length in
/// μm not above `max_length_um`. Returns the x where the label starts (what is left of it is free).
int draw_scale_bar(Canvas& canvas, int right_x, int top_y, double px_per_um, double max_length_um,
                   const TextLayout& layout);

/// Writes 8-bit grey PNG when the canvas is grey, 8-bit RGB otherwise. Throws std::runtime_error
/// when the file cannot be written.
void write_png(const Canvas& canvas, const std::filesystem::path& file);
/// Reads any PNG as 8-bit RGB (alpha composed over white). Throws InputError if unreadable.
Canvas read_png(const std::filesystem::path& file);

}  // namespace cermet::io
