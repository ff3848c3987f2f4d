// gyro-report's plot renderer (see plot_renderer.h): one plplot/cairo
// renderer into memory for every format, and the figure files.
#include "plot_renderer.h"

#include <fmt/format.h>
#include <plstream.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <tuple>

#include "escape.h"
#include "gyro_apps/comma_list.h"
#include "report.h"
#include "svg_markup.h"

namespace gyro::report {
namespace {

// Page size: pixels for PNG, points for SVG and PDF (cairo's units; the SVG
// root is then relabelled px, see annotate_svg()).
constexpr PLINT kPageWidth = 1000;
constexpr PLINT kPageHeight = 680;

// cmap0 indices.
// Okabe & Ito's colour-blind-safe palette (yellow left out: unreadable on white).
constexpr std::array<std::array<PLINT, 3>, 7> kSeriesRgb{
    {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167}, {230, 159, 0}, {86, 180, 233}, {0, 0, 0}}};
constexpr PLINT kWhite = 0, kBlack = 1, kGrid = 2, kMidGrey = 3, kFirstSeries = 4;
constexpr auto kFirstBand = kFirstSeries + static_cast<PLINT>(kSeriesRgb.size());  ///< the palette's tints
constexpr auto kColours = kFirstBand + static_cast<PLINT>(kSeriesRgb.size());
constexpr double kBandTint = 0.25;  ///< a band's colour: this much of the series colour, the rest white

/// plplot treats '#' as its escape character: double it in text.
std::string pl_text(std::string_view s) {
  std::string out;
  for (const char c : s) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

/// A value label with 4 significant-ish decimals, as the tables print slopes.
std::string value_text(double v) { return fmt::format("{:.4f}", v); }

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  [[nodiscard]] bool empty() const { return lo > hi; }
};

/// Pads [lo, hi] by `fraction` of its span (or by 1 around a single value).
Range padded(Range r, double fraction) {
  double span = r.hi - r.lo;
  if (!(span > 0.0)) {
    const double half = r.lo == 0.0 ? 1.0 : std::fabs(r.lo) * 0.5;
    return Range{r.lo - half, r.hi + half};
  }
  return Range{r.lo - span * fraction, r.hi + span * fraction};
}

/// The open_memstream buffer plplot writes to; plplot fcloses the FILE at
/// the end of the stream (plend1 -> driver tidy -> plCloseFile), which
/// finalises the buffer; we free it.
struct MemBuffer {
  char* data = nullptr;
  std::size_t size = 0;
  ~MemBuffer() { std::free(data); }
};

/// log10 of v on a log axis (nullopt for v <= 0 or non-finite), v itself on a linear one.
std::optional<double> axis_value(double v, bool log) {
  if (!std::isfinite(v)) return std::nullopt;
  if (!log) return v;
  if (!(v > 0.0)) return std::nullopt;
  return std::log10(v);
}

/// Series `s` in axis units, points with a non-finite or (log axis)
/// non-positive x or y left out; `lo`/`hi` are the bar or band ends (NaN:
/// none at that point; on a log axis an end <= 0 is clipped to `floor`).
struct AxisSeries {
  std::vector<PLFLT> x, y, lo, hi;
};

AxisSeries axis_series(const Series& s, const Plot& plot, double floor) {
  AxisSeries a;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    const auto x = axis_value(s.x[i], plot.log_x);
    const auto y = axis_value(s.y[i], plot.log_y);
    if (!x || !y) continue;
    a.x.push_back(*x);
    a.y.push_back(*y);
    double lo = kNaN, hi = kNaN;
    if (!s.y_err.empty() && std::isfinite(s.y_err[i]) && s.y_err[i] != 0.0) {
      lo = s.y[i] - std::fabs(s.y_err[i]);
      hi = s.y[i] + std::fabs(s.y_err[i]);
    } else if (!s.y_low.empty() && std::isfinite(s.y_low[i]) && std::isfinite(s.y_high[i])) {
      lo = s.y_low[i];
      hi = s.y_high[i];
    }
    if (std::isfinite(lo) && std::isfinite(hi) && plot.log_y) {
      hi = hi > 0.0 ? std::log10(hi) : kNaN;
      lo = std::isfinite(hi) ? (lo > 0.0 ? std::log10(lo) : floor) : kNaN;
    }
    a.lo.push_back(lo);
    a.hi.push_back(hi);
  }
  return a;
}

/// The plot's data ranges, in axis units (log10 on a log axis). Error bars
/// and bands widen y.
struct Extent {
  Range x, y;
};

Result<Extent> data_extent(const Plot& plot) {
  Extent e;
  for (const Series& s : plot.series) {
    const bool have_ends = !s.y_low.empty() || !s.y_high.empty();
    if (s.x.size() != s.y.size() || (!s.y_err.empty() && s.y_err.size() != s.y.size()) ||
        (have_ends && (s.y_low.size() != s.y.size() || s.y_high.size() != s.y.size()))) {
      return make_error(Errc::invalid_argument,
                        fmt::format("plot '{}': series '{}' has mismatched lengths", plot.title, s.label));
    }
    if (have_ends && !s.y_err.empty()) {
      return make_error(Errc::invalid_argument,
                        fmt::format("plot '{}': series '{}' has both symmetric and asymmetric error bars",
                                    plot.title, s.label));
    }
    // A bar end <= 0 on a log axis does not widen the range (NaN floor).
    const AxisSeries a = axis_series(s, plot, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < a.x.size(); ++i) {
      e.x.add(a.x[i]);
      e.y.add(a.y[i]);
      e.y.add(a.lo[i]);  // Range::add skips NaN
      e.y.add(a.hi[i]);
    }
  }
  if (e.x.empty() || e.y.empty()) {
    return make_error(Errc::invalid_argument,
                      fmt::format("plot '{}': no finite point to draw{}", plot.title,
                                  plot.log_x || plot.log_y ? " (a log axis needs positive values)" : ""));
  }
  return e;
}

/// One labelled tick: where (axis units) and its text for plplot and for people.
struct Tick {
  double at = 0;
  std::string pl_text;     ///< with plplot's escapes (#u superscript, #d back)
  std::string plain_text;  ///< e.g. "10^-2"
};

/// The axes' ranges (axis units) and the ticks labelled by the renderer
/// itself (log axes; a linear axis leaves its labels to plplot).
struct Layout {
  Range x, y;
  std::vector<Tick> x_ticks, y_ticks;
  double x_decade_step = 1, y_decade_step = 1;  ///< log axes: decades between labelled ticks
};

/// A log axis range: padded a little, and out to the neighbouring decades
/// when it would otherwise hold fewer than two of them.
Range log_range(Range r) {
  const double span = r.hi - r.lo;
  Range p = span > 0.0 ? Range{r.lo - 0.03 * span, r.hi + 0.03 * span} : Range{r.lo - 0.5, r.hi + 0.5};
  if (std::floor(p.hi) - std::ceil(p.lo) < 1.0) {
    p.lo = std::floor(p.lo);
    p.hi = std::ceil(p.hi);
    if (p.hi - p.lo < 1.0) p.hi = p.lo + 1.0;
  }
  return p;
}

/// The decades inside `r` (log10 units), at most about 8 labelled.
std::vector<Tick> decade_ticks(Range r, double& step) {
  const double first = std::ceil(r.lo - 1e-9), last = std::floor(r.hi + 1e-9);
  const double count = last - first + 1.0;
  step = std::max(1.0, std::ceil(count / 8.0));
  std::vector<Tick> ticks;
  for (double k = first; k <= last + 1e-9; k += step) {
    const int e = static_cast<int>(std::lround(k));
    ticks.push_back(Tick{k, fmt::format("10#u{}#d", e), fmt::format("10^{}", e)});
  }
  return ticks;
}

Layout layout_of(const Plot& plot, const Extent& ext) {
  Layout l;
  Range xr = ext.x, yr = ext.y;
  if (plot.log_x && plot.x_ticks_at_data) {
    xr = padded(xr, 0.08);
    if (xr.hi - xr.lo < 1.0) {  // at least a decade across
      const double mid = 0.5 * (xr.lo + xr.hi);
      xr = Range{mid - 0.5, mid + 0.5};
    }
    std::set<double> xs;
    for (const Series& s : plot.series) {
      for (double x : s.x) {
        if (std::isfinite(x) && x > 0.0) xs.insert(x);
      }
    }
    for (double x : xs)
      l.x_ticks.push_back(Tick{std::log10(x), fmt::format("{:g}", x), fmt::format("{:g}", x)});
  } else if (plot.log_x) {
    xr = log_range(xr);
    l.x_ticks = decade_ticks(xr, l.x_decade_step);
  } else {
    xr = xr.hi > xr.lo ? xr : padded(xr, 0.05);
  }
  if (plot.log_y) {
    yr = log_range(yr);
    l.y_ticks = decade_ticks(yr, l.y_decade_step);
  } else {
    if (plot.y_from_zero) yr.add(0.0);
    if (plot.zero_line) yr.add(0.0);
    const bool values =
        std::any_of(plot.series.begin(), plot.series.end(), [](const Series& s) { return s.values; });
    yr = padded(yr, values ? 0.10 : 0.06);  // room for the value labels
    if (plot.y_from_zero && ext.y.lo >= 0.0) yr.lo = 0.0;
    if (plot.legend_inside) yr.hi += 0.15 * (yr.hi - yr.lo);  // room for the legend over the data
  }
  l.x = xr;
  l.y = yr;
  return l;
}

const char* device_name(PlotFormat f) {
  switch (f) {
    case PlotFormat::png:
      return "pngcairo";
    case PlotFormat::svg:
      return "svgcairo";
    case PlotFormat::pdf:
      return "pdfcairo";
  }
  return "pngcairo";
}

/// cmap0 index of series k's colour and of its band tint.
PLINT series_colour(std::size_t k) { return kFirstSeries + static_cast<PLINT>(k % kSeriesRgb.size()); }
PLINT band_colour(std::size_t k) { return kFirstBand + static_cast<PLINT>(k % kSeriesRgb.size()); }

/// Series k's palette slot: its own colour, or its position.
std::size_t palette_slot(const Plot& plot, std::size_t k) {
  const int c = plot.series[k].colour;
  return c >= 0 ? static_cast<std::size_t>(c) : k;
}

/// Line style of a palette slot: solid for the first palette, then dashes.
PLINT slot_style(std::size_t slot) { return 1 + static_cast<PLINT>((slot / kSeriesRgb.size()) % 8); }

/// Draws `ticks` as labels along a log axis ("b" bottom or "lv" left).
void label_ticks(plstream& pls, const std::vector<Tick>& ticks, Range r, bool x_axis) {
  for (const Tick& t : ticks) {
    const double pos = (t.at - r.lo) / (r.hi - r.lo);
    if (x_axis) {
      pls.mtex("b", 1.6, pos, 0.5, t.pl_text.c_str());
    } else {
      pls.mtex("lv", 0.8, pos, 1.0, t.pl_text.c_str());
    }
  }
}

/// The whole drawing, on an initialised stream.
void draw(plstream& pls, const Plot& plot, const Layout& lay) {
  const bool legend =
      std::any_of(plot.series.begin(), plot.series.end(), [](const Series& s) { return !s.label.empty(); }) &&
      plot.series.size() > 1;
  pls.adv(0);
  pls.schr(0.0, 1.15);
  // Viewport (normalised page coordinates): room for labels, and on the
  // right for the legend when there is one (wider for labels over 8 characters).
  std::size_t longest = 0;
  for (const Series& s : plot.series) longest = std::max(longest, s.label.size());
  const PLFLT legend_room = 0.015 * static_cast<double>(longest > 8 ? longest - 8 : 0);
  const PLFLT vx_lo = 0.12, vx_hi = legend && !plot.legend_inside ? 0.81 - legend_room : 0.96, vy_lo = 0.125,
              vy_hi = 0.905;
  pls.vpor(vx_lo, vx_hi, vy_lo, vy_hi);
  const Range xr = lay.x, yr = lay.y;
  pls.wind(xr.lo, xr.hi, yr.lo, yr.hi);

  // Page size in mm, to turn millimetres into world units.
  PLFLT px_lo, px_hi, py_lo, py_hi;
  pls.gspa(px_lo, px_hi, py_lo, py_hi);
  const double mm_x = (xr.hi - xr.lo) / ((vx_hi - vx_lo) * (px_hi - px_lo));
  const double mm_y = (yr.hi - yr.lo) / ((vy_hi - vy_lo) * (py_hi - py_lo));

  // The series in axis units (a bar end <= 0 on a log axis reaches the bottom).
  std::vector<AxisSeries> data;
  for (const Series& s : plot.series) data.push_back(axis_series(s, plot, yr.lo));

  // Bands first, behind the grid and everything else: one polygon per run of
  // points with both edges.
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    if (!plot.series[k].band) continue;
    const AxisSeries& a = data[k];
    pls.col0(band_colour(palette_slot(plot, k)));
    std::size_t i = 0;
    while (i < a.x.size()) {
      std::vector<PLFLT> px, py;
      std::size_t j = i;
      for (; j < a.x.size() && std::isfinite(a.lo[j]) && std::isfinite(a.hi[j]); ++j) {
        px.push_back(a.x[j]);
        py.push_back(a.hi[j]);
      }
      for (std::size_t m = j; m > i; --m) {
        px.push_back(a.x[m - 1]);
        py.push_back(a.lo[m - 1]);
      }
      if (j - i >= 2) pls.fill(static_cast<PLINT>(px.size()), px.data(), py.data());
      i = j + 1;
    }
  }

  // Grid (light grey), then the frame, ticks and numbers (black). A log axis
  // has a grid line at every labelled decade, the N axis at every N.
  pls.width(1.0);
  pls.col0(kGrid);
  const bool x_custom = plot.log_x && plot.x_ticks_at_data;
  if (x_custom) {
    for (const Tick& t : lay.x_ticks) pls.join(t.at, yr.lo, t.at, yr.hi);
  }
  pls.box(x_custom ? "" : "g", plot.log_x ? lay.x_decade_step : 0.0, 0, "g",
          plot.log_y ? lay.y_decade_step : 0.0, 0);
  if (!plot.log_y && plot.zero_line && yr.lo < 0.0 && yr.hi > 0.0) {
    pls.col0(kMidGrey);
    pls.lsty(2);
    pls.join(xr.lo, 0.0, xr.hi, 0.0);
    pls.lsty(1);
  }
  pls.col0(kBlack);
  // Log axes: plplot ticks the decades ("l": minor ticks at 2..9 x 10^k);
  // the labels are ours, so the SVG's <desc> can list exactly what is drawn.
  pls.box(plot.log_x ? "bcstl" : "bcnstf", plot.log_x ? (x_custom ? 1.0 : lay.x_decade_step) : 0.0, 0,
          plot.log_y ? "bcstvl" : "bcnstvf", plot.log_y ? lay.y_decade_step : 0.0, 0);
  if (plot.log_x) label_ticks(pls, lay.x_ticks, xr, true);
  if (plot.log_y) label_ticks(pls, lay.y_ticks, yr, false);
  pls.mtex("b", 3.2, 0.5, 0.5, pl_text(plot.x_label).c_str());
  // The y label clears the widest tick label (on a linear axis estimated
  // like plplot's fixed-point labels: decimals from a step of about a fifth
  // of the range; on a log axis "10" and a superscript exponent).
  double chars = 0;
  if (plot.log_y) {
    for (const Tick& t : lay.y_ticks) {
      chars = std::max(chars, 3.2 + 0.9 * static_cast<double>(t.plain_text.size() - 3));
    }
  } else {
    const double step = (yr.hi - yr.lo) / 5.0;
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step))));
    chars = static_cast<double>(std::max(fmt::format("{:.{}f}", yr.lo, decimals).size(),
                                         fmt::format("{:.{}f}", yr.hi, decimals).size()));
  }
  pls.mtex("l", 2.0 + 0.62 * chars, 0.5, 0.5, pl_text(plot.y_label).c_str());
  pls.schr(0.0, 1.3);
  pls.mtex("t", 1.6, 0.5, 0.5, pl_text(plot.title).c_str());
  pls.schr(0.0, 1.15);

  // The data, clipped to the viewport.
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const Series& s = plot.series[k];
    const AxisSeries& a = data[k];
    const std::size_t slot = palette_slot(plot, k);
    const auto n = static_cast<PLINT>(a.x.size());
    pls.col0(series_colour(slot));
    if (!s.band) {
      std::vector<PLFLT> bx, lo, hi;  // only the bars with a length
      for (std::size_t i = 0; i < a.x.size(); ++i) {
        if (!std::isfinite(a.lo[i]) || !(a.hi[i] > a.lo[i])) continue;
        bx.push_back(a.x[i]);
        lo.push_back(a.lo[i]);
        hi.push_back(a.hi[i]);
      }
      pls.width(1.5);
      pls.smin(0.0, 2.5);  // error-bar cap length
      if (!bx.empty()) pls.erry(static_cast<PLINT>(bx.size()), bx.data(), lo.data(), hi.data());
    }
    if (s.line && n > 1) {
      pls.width(s.markers ? 1.8 : 1.6);
      pls.lsty(slot_style(slot));
      pls.line(n, a.x.data(), a.y.data());
      pls.lsty(1);
    }
    if (s.markers) {
      constexpr int kSides = 24;
      constexpr double kRadiusMm = 1.3;
      for (std::size_t i = 0; i < a.x.size(); ++i) {
        std::array<PLFLT, kSides> cx{}, cy{};
        for (int j = 0; j < kSides; ++j) {
          const double ang = 2.0 * std::numbers::pi * j / kSides;
          cx[static_cast<std::size_t>(j)] = a.x[i] + kRadiusMm * mm_x * std::cos(ang);
          cy[static_cast<std::size_t>(j)] = a.y[i] + kRadiusMm * mm_y * std::sin(ang);
        }
        pls.fill(kSides, cx.data(), cy.data());
      }
    }
    if (s.values) {
      pls.col0(kBlack);
      pls.schr(0.0, 0.95);
      for (std::size_t i = 0; i < a.x.size(); ++i) {
        // right of the point, or left of it near the right edge
        const bool left = a.x[i] > xr.lo + 0.8 * (xr.hi - xr.lo);
        const double value = plot.log_y ? std::pow(10.0, a.y[i]) : a.y[i];
        pls.ptex(a.x[i] + (left ? -2.2 : 2.2) * mm_x, a.y[i] + 1.6 * mm_y, 1.0, 0.0, left ? 1.0 : 0.0,
                 value_text(value).c_str());
      }
      pls.schr(0.0, 1.15);
    }
  }

  // Legend outside the frame, top right (or inside the frame, top right). A
  // band shows as a tinted box behind its line.
  std::vector<std::size_t> in_legend;
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    if (!plot.series[k].label.empty()) in_legend.push_back(k);
  }
  if (legend && !in_legend.empty()) {
    const auto nl = static_cast<PLINT>(in_legend.size());
    std::vector<PLINT> opts(in_legend.size(), PL_LEGEND_LINE), text_colors(in_legend.size(), kBlack),
        line_colors(in_legend.size()), line_styles(in_legend.size()), box_colors(in_legend.size(), 0),
        box_patterns(in_legend.size(), 0), symbol_colors(in_legend.size(), 0),
        symbol_numbers(in_legend.size(), 0);
    std::vector<PLFLT> line_widths(in_legend.size(), 2.5), box_scales(in_legend.size(), 0.0),
        box_line_widths(in_legend.size(), 0.0), symbol_scales(in_legend.size(), 0.0);
    std::vector<std::string> texts;
    std::vector<const char*> text_ptrs, symbols(in_legend.size(), "");
    for (std::size_t k = 0; k < in_legend.size(); ++k) {
      const std::size_t idx = in_legend[k];
      const std::size_t slot = palette_slot(plot, idx);
      line_colors[k] = series_colour(slot);
      line_styles[k] = slot_style(slot);
      if (plot.series[idx].band) {
        opts[k] = PL_LEGEND_COLOR_BOX | (plot.series[idx].line ? PL_LEGEND_LINE : 0);
        box_colors[k] = band_colour(slot);
        box_scales[k] = 1.0;
      }
      texts.push_back(pl_text(plot.series[idx].label));
    }
    for (const auto& t : texts) text_ptrs.push_back(t.c_str());
    PLFLT w = 0.0, h = 0.0;
    pls.schr(0.0, 1.05);
    const PLINT position = plot.legend_inside ? PL_POSITION_RIGHT | PL_POSITION_TOP | PL_POSITION_INSIDE
                                              : PL_POSITION_RIGHT | PL_POSITION_OUTSIDE;
    pls.legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position,
               plot.legend_inside ? 0.02 : 0.015, plot.legend_inside ? 0.03 : 0.0, 0.05, kWhite, kGrid, 1, 0,
               0, nl, opts.data(), 0.8, 0.95, 2.0, 0.0, text_colors.data(), text_ptrs.data(),
               box_colors.data(), box_patterns.data(), box_scales.data(), box_line_widths.data(),
               line_colors.data(), line_styles.data(), line_widths.data(), symbol_colors.data(),
               symbol_scales.data(), symbol_numbers.data(), symbols.data());
  }
}

/// The ticks' labels as plain text, for the SVG's <desc>.
std::vector<std::string> plain_texts(const std::vector<Tick>& ticks) {
  std::vector<std::string> out;
  for (const Tick& t : ticks) out.push_back(t.plain_text);
  return out;
}

}  // namespace

std::string_view format_name(PlotFormat f) noexcept {
  switch (f) {
    case PlotFormat::png:
      return "png";
    case PlotFormat::svg:
      return "svg";
    case PlotFormat::pdf:
      return "pdf";
  }
  return "?";
}

std::optional<PlotFormat> plot_format_named(std::string_view name) noexcept {
  for (const PlotFormat f : {PlotFormat::png, PlotFormat::svg, PlotFormat::pdf}) {
    const std::string_view want = format_name(f);
    if (name.size() == want.size() && std::equal(name.begin(), name.end(), want.begin(), [](char a, char b) {
          return std::tolower(static_cast<unsigned char>(a)) == static_cast<unsigned char>(b);
        }))
      return f;
  }
  return std::nullopt;
}

Result<std::vector<PlotFormat>> parse_plot_formats(std::string_view list) {
  std::vector<PlotFormat> out;
  for (const std::string_view raw : apps::split_comma_list(list)) {
    std::string item(raw);
    for (char& ch : item) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    const std::optional<PlotFormat> f = plot_format_named(item);
    if (!f) {
      return make_error(
          Errc::invalid_argument,
          fmt::format("--plot-format: '{}' is not a format (give png, svg, pdf, comma-separated)", item));
    }
    if (std::find(out.begin(), out.end(), *f) != out.end()) {
      return make_error(Errc::invalid_argument, fmt::format("--plot-format: '{}' given twice", item));
    }
    out.push_back(*f);
  }
  return out;
}

// plplot calls exit() on internal errors, so it is kept away from them: it
// gets only finite data and non-empty ranges (data_extent() checks first),
// and its own memory stream, never a file name.
Result<std::string> render(const Plot& plot, PlotFormat f) {
  auto ext = data_extent(plot);
  if (!ext) return std::move(ext).error();
  const Layout lay = layout_of(plot, *ext);
  MemBuffer buf;
  std::FILE* out = open_memstream(&buf.data, &buf.size);
  if (out == nullptr) return make_error(Errc::io_error, "cannot open an in-memory stream for the figure");
  {
    plstream pls;
    pls.sdev(device_name(f));
    pls.sfile(out);  // plplot writes here and fcloses it at the end of the stream
    pls.spage(0.0, 0.0, kPageWidth, kPageHeight, 0, 0);
    pls.scolbg(255, 255, 255);
    pls.setopt("text_anti_aliasing", "2");
    pls.setopt("graphics_anti_aliasing", "2");
    pls.init();
    // plplot's default is a black page with red lines: every colour is set.
    pls.scmap0n(kColours);
    pls.scol0(kWhite, 255, 255, 255);
    pls.scol0(kBlack, 0, 0, 0);
    pls.scol0(kGrid, 222, 222, 222);
    pls.scol0(kMidGrey, 140, 140, 140);
    for (std::size_t k = 0; k < kSeriesRgb.size(); ++k) {
      const auto& rgb = kSeriesRgb[k];
      pls.scol0(kFirstSeries + static_cast<PLINT>(k), rgb[0], rgb[1], rgb[2]);
      auto tint = [](PLINT c) { return static_cast<PLINT>(std::lround(255.0 - kBandTint * (255.0 - c))); };
      pls.scol0(kFirstBand + static_cast<PLINT>(k), tint(rgb[0]), tint(rgb[1]), tint(rgb[2]));
    }
    draw(pls, plot, lay);
  }  // ~plstream: plend1 finishes the page and closes `out`
  std::string bytes(buf.data == nullptr ? "" : std::string(buf.data, buf.size));
  if (bytes.empty())
    return make_error(Errc::io_error,
                      fmt::format("plot '{}': the {} driver wrote nothing", plot.title, format_name(f)));
  // cairo's SVG draws text as glyph paths: a <title> and a <desc> make the
  // figure readable to screen readers and searches.
  if (f == PlotFormat::svg)
    return annotate_svg(std::move(bytes), plot, plain_texts(lay.x_ticks), plain_texts(lay.y_ticks));
  return bytes;
}

Result<std::vector<std::filesystem::path>> write_figures(const std::filesystem::path& dir,
                                                         const std::vector<Figure>& figures,
                                                         const std::vector<PlotFormat>& formats) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    return make_error(Errc::io_error,
                      fmt::format("{}: cannot create the plots directory{}", dir.generic_string(),
                                  ec ? ": " + ec.message() : std::string()));
  }
  std::vector<std::filesystem::path> written;
  for (const Figure& fig : figures) {
    for (PlotFormat f : formats) {
      auto bytes = render(fig.plot, f);
      if (!bytes) return std::move(bytes).error();
      const std::filesystem::path path = dir / fmt::format("{}.{}", fig.stem, format_name(f));
      if (auto w = write_output(path.string(), *bytes); !w) return std::move(w).error();
      written.push_back(path);
    }
  }
  return written;
}

}  // namespace gyro::report

#if defined(__SANITIZE_ADDRESS__)
// fontconfig, pango and libltdl (plplot's driver loader) keep caches for the
// life of the process that LeakSanitizer reports as leaks at exit; they are
// not ours and not growing, so a sanitizer build of gyro-report ignores them.
extern "C" const char* __lsan_default_suppressions();  // NOLINT: the sanitizer's hooks
extern "C" const char* __lsan_default_options();       // NOLINT
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\nleak:libpango\nleak:libltdl.so\nleak:libcairo.so\nleak:libglib-2.0.so\n"
         "leak:libharfbuzz.so\nleak:libfreetype.so\n";
}
#endif
