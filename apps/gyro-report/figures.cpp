// gyro-report's figures (see figures.h): the paper's plots as data, and one
// plplot/cairo renderer into memory.
#include "figures.h"

#include "escape.h"

#include <fmt/format.h>
#include <plstream.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <set>

namespace gyro::report {
namespace {

// Page size: pixels for PNG, points for SVG and PDF (cairo's units; the SVG
// root is then relabelled px, see annotate_svg()).
constexpr PLINT kPageWidth = 1000;
constexpr PLINT kPageHeight = 680;

// cmap0 indices.
constexpr PLINT kWhite = 0, kBlack = 1, kGrid = 2, kMidGrey = 3, kFirstSeries = 4;
// Okabe & Ito's colour-blind-safe palette (yellow left out: unreadable on white).
constexpr std::array<std::array<PLINT, 3>, 7> kSeriesRgb{
    {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167}, {230, 159, 0}, {86, 180, 233}, {0, 0, 0}}};

/// The paper's figure number for a yaw plot of N, 0 when N is not one of its.
int paper_yaw_figure(int samples) {
  switch (samples) {
    case 10:
      return 3;
    case 50:
      return 4;
    case 100:
      return 5;
    case 500:
      return 6;
    case 1000:
      return 7;
    default:
      return 0;
  }
}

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

Result<std::vector<PlotFormat>> parse_plot_formats(std::string_view list) {
  std::vector<PlotFormat> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = list.find(',', start);
    std::string item(
        list.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    for (char& ch : item) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    std::optional<PlotFormat> f;
    for (PlotFormat candidate : {PlotFormat::png, PlotFormat::svg, PlotFormat::pdf}) {
      if (item == format_name(candidate)) f = candidate;
    }
    if (!f) {
      return make_error(
          Errc::invalid_argument,
          fmt::format("--plot-format: '{}' is not a format (give png, svg, pdf, comma-separated)", item));
    }
    if (std::find(out.begin(), out.end(), *f) != out.end()) {
      return make_error(Errc::invalid_argument, fmt::format("--plot-format: '{}' given twice", item));
    }
    out.push_back(*f);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<Figure> campaign_figures(const Campaign& c, const std::vector<RunTrace>& traces) {
  std::vector<Figure> figures;
  // Fig. 3-7: yaw against time, one per N, rounds overlaid.
  std::map<int, std::vector<const RunTrace*>> by_n;
  for (const RunTrace& t : traces) by_n[t.samples].push_back(&t);
  for (auto& [n, runs] : by_n) {
    std::sort(runs.begin(), runs.end(),
              [](const RunTrace* a, const RunTrace* b) { return a->round < b->round; });
    Figure fig;
    fig.stem = fmt::format("yaw_n{}", n);
    const int number = paper_yaw_figure(n);
    const std::string paper = number > 0 ? fmt::format(" (paper Fig. {})", number) : std::string();
    fig.plot.title = fmt::format("Yaw against time, N = {}, {} round{}{}", n, runs.size(),
                                 runs.size() == 1 ? "" : "s", paper);
    fig.plot.x_label = "Time since the first reading, t (s)";
    fig.plot.y_label = "Yaw (deg)";
    fig.plot.zero_line = true;
    for (const RunTrace* r : runs) {
      Series s;
      s.label = fmt::format("Round {}", r->round);
      for (const XYPoint& p : r->points) {
        s.x.push_back(p.x);
        s.y.push_back(p.y);
      }
      fig.plot.series.push_back(std::move(s));
    }
    fig.caption = fmt::format(
        "Integrated yaw of the still sensor against time for N = {} ({} round{}, one line each; at most {} "
        "points a "
        "run, min/max kept per bucket so spikes show). The ideal angle is 0 deg (dashed).",
        n, runs.size(), runs.size() == 1 ? "" : "s", kTracePoints);
    figures.push_back(std::move(fig));
  }

  // Fig. 8: average slope with standard-error bars; Fig. 9: maximum slope.
  Figure avg;
  avg.stem = "average_slope";
  avg.plot.title = "Average drift slope against N (paper Fig. 8)";
  avg.plot.x_label = "Samples for the bias estimate, N (log scale)";
  avg.plot.y_label = "Average drift slope (deg/s)";
  avg.plot.log_x = true;
  avg.plot.y_from_zero = true;
  Series a;
  a.label = "Average of the rounds +- 1 standard error";
  a.markers = true;
  a.values = true;
  bool any_se = false;
  for (const Condition& cond : c.conditions) {
    a.x.push_back(cond.samples);
    a.y.push_back(cond.average.slope_dps);
    a.y_err.push_back(cond.standard_error ? cond.standard_error->slope_dps : 0.0);
    any_se = any_se || cond.standard_error.has_value();
  }
  if (!any_se) {
    a.y_err.clear();
    a.label = "Average of the rounds (one round: no standard error)";
  }
  avg.plot.series.push_back(std::move(a));
  avg.caption =
      "Average drift slope of the rounds at each N, with error bars of one standard error (sample standard "
      "deviation / sqrt(rounds)).";
  figures.push_back(std::move(avg));

  Figure mx;
  mx.stem = "max_slope";
  mx.plot.title = "Maximum drift slope against N (paper Fig. 9)";
  mx.plot.x_label = "Samples for the bias estimate, N (log scale)";
  mx.plot.y_label = "Maximum drift slope (deg/s)";
  mx.plot.log_x = true;
  mx.plot.y_from_zero = true;
  Series m;
  m.label = "Largest slope of the rounds";
  m.markers = true;
  m.values = true;
  for (const Condition& cond : c.conditions) {
    m.x.push_back(cond.samples);
    m.y.push_back(cond.max_slope_dps);
  }
  mx.plot.series.push_back(std::move(m));
  mx.caption = "The largest drift slope among the rounds at each N (the worst run).";
  figures.push_back(std::move(mx));
  return figures;
}

void overlay_prediction(std::vector<Figure>& figures, const PredictionOverlay& p) {
  for (Figure& fig : figures) {
    const bool avg = fig.stem == "average_slope", mx = fig.stem == "max_slope";
    if (!avg && !mx) continue;
    const std::vector<double>& y = avg ? p.mean_dps : p.expected_max_dps;
    if (y.empty() || y.size() != p.samples.size()) continue;
    if (!fig.plot.series.empty()) {
      fig.plot.series.front().label =
          avg ? (fig.plot.series.front().y_err.empty() ? "measured (mean)" : "measured (mean +- 1 SE)")
              : "measured (largest round)";
    }
    fig.plot.legend_inside = true;
    Series s;
    s.label = fmt::format("predicted (model {})", p.model);
    s.x = p.samples;
    s.y = y;
    s.markers = true;
    fig.plot.series.push_back(std::move(s));
    fig.caption +=
        avg ? fmt::format(
                  " The second line is the predicted mean slope from the noise model ({}; closed form).",
                  p.model)
            : fmt::format(
                  " The second line is the predicted expected maximum over {} rounds from the noise "
                  "model ({}; Monte Carlo).",
                  p.rounds, p.model);
  }
}

namespace {

/// The plot's data ranges (x in log10 when log_x). Error bars widen y.
struct Extent {
  Range x, y;
};

Result<Extent> data_extent(const Plot& plot) {
  Extent e;
  for (const Series& s : plot.series) {
    if (s.x.size() != s.y.size() || (!s.y_err.empty() && s.y_err.size() != s.y.size())) {
      return make_error(Errc::invalid_argument,
                        fmt::format("plot '{}': series '{}' has mismatched lengths", plot.title, s.label));
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (plot.log_x && !(s.x[i] > 0.0)) continue;
      e.x.add(plot.log_x ? std::log10(s.x[i]) : s.x[i]);
      const double err = s.y_err.empty() || !std::isfinite(s.y_err[i]) ? 0.0 : std::fabs(s.y_err[i]);
      e.y.add(s.y[i] - err);
      e.y.add(s.y[i] + err);
    }
  }
  if (e.x.empty() || e.y.empty()) {
    return make_error(Errc::invalid_argument, fmt::format("plot '{}': no finite point to draw", plot.title));
  }
  return e;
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

/// The whole drawing, on an initialised stream.
void draw(plstream& pls, const Plot& plot, const Extent& ext) {
  const bool legend =
      std::any_of(plot.series.begin(), plot.series.end(), [](const Series& s) { return !s.label.empty(); }) &&
      plot.series.size() > 1;
  pls.adv(0);
  pls.schr(0.0, 1.15);
  // Viewport (normalised page coordinates): room for labels, and on the
  // right for the legend when there is one.
  const PLFLT vx_lo = 0.12, vx_hi = legend && !plot.legend_inside ? 0.81 : 0.96, vy_lo = 0.125, vy_hi = 0.905;
  pls.vpor(vx_lo, vx_hi, vy_lo, vy_hi);

  Range xr = ext.x, yr = ext.y;
  if (plot.y_from_zero) yr.add(0.0);
  if (plot.zero_line) yr.add(0.0);
  xr = plot.log_x ? padded(xr, 0.08) : (xr.hi > xr.lo ? xr : padded(xr, 0.05));
  if (plot.log_x && xr.hi - xr.lo < 1.0) {  // at least a decade across
    const double mid = 0.5 * (xr.lo + xr.hi);
    xr = Range{mid - 0.5, mid + 0.5};
  }
  const bool values =
      std::any_of(plot.series.begin(), plot.series.end(), [](const Series& s) { return s.values; });
  yr = padded(yr, values ? 0.10 : 0.06);  // room for the value labels
  if (plot.y_from_zero && ext.y.lo >= 0.0) yr.lo = 0.0;
  pls.wind(xr.lo, xr.hi, yr.lo, yr.hi);

  // Page size in mm, to turn millimetres into world units.
  PLFLT px_lo, px_hi, py_lo, py_hi;
  pls.gspa(px_lo, px_hi, py_lo, py_hi);
  const double mm_x = (xr.hi - xr.lo) / ((vx_hi - vx_lo) * (px_hi - px_lo));
  const double mm_y = (yr.hi - yr.lo) / ((vy_hi - vy_lo) * (py_hi - py_lo));

  // Grid first (light grey), then the frame, ticks and numbers (black).
  pls.width(1.0);
  pls.col0(kGrid);
  std::vector<double> tick_x;  // log axis: a labelled tick at every distinct N
  if (plot.log_x) {
    std::set<double> xs;
    for (const Series& s : plot.series) {
      for (double x : s.x) {
        if (std::isfinite(x) && x > 0.0) xs.insert(x);
      }
    }
    tick_x.assign(xs.begin(), xs.end());
    for (double x : tick_x) pls.join(std::log10(x), yr.lo, std::log10(x), yr.hi);
    pls.box("", 0.0, 0, "g", 0.0, 0);
  } else {
    pls.box("g", 0.0, 0, "g", 0.0, 0);
  }
  if (plot.zero_line && yr.lo < 0.0 && yr.hi > 0.0) {
    pls.col0(kMidGrey);
    pls.lsty(2);
    pls.join(xr.lo, 0.0, xr.hi, 0.0);
    pls.lsty(1);
  }
  pls.col0(kBlack);
  if (plot.log_x) {
    pls.box("bcstl", 0.0, 0, "bcnstvf", 0.0, 0);
    for (double x : tick_x) {
      const double pos = (std::log10(x) - xr.lo) / (xr.hi - xr.lo);
      pls.mtex("b", 1.6, pos, 0.5, fmt::format("{:g}", x).c_str());
    }
  } else {
    pls.box("bcnstf", 0.0, 0, "bcnstvf", 0.0, 0);
  }
  pls.mtex("b", 3.2, 0.5, 0.5, pl_text(plot.x_label).c_str());
  // The y label clears the widest tick number (estimated like plplot's
  // fixed-point labels: decimals from a step of about a fifth of the range).
  const double step = (yr.hi - yr.lo) / 5.0;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step))));
  const std::size_t chars = std::max(fmt::format("{:.{}f}", yr.lo, decimals).size(),
                                     fmt::format("{:.{}f}", yr.hi, decimals).size());
  pls.mtex("l", 2.0 + 0.62 * static_cast<double>(chars), 0.5, 0.5, pl_text(plot.y_label).c_str());
  pls.schr(0.0, 1.3);
  pls.mtex("t", 1.6, 0.5, 0.5, pl_text(plot.title).c_str());
  pls.schr(0.0, 1.15);

  // The data, clipped to the viewport.
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const Series& s = plot.series[k];
    const PLINT colour = kFirstSeries + static_cast<PLINT>(k % kSeriesRgb.size());
    const PLINT style = 1 + static_cast<PLINT>((k / kSeriesRgb.size()) % 8);
    std::vector<PLFLT> x, y, err;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (plot.log_x && !(s.x[i] > 0.0))) continue;
      x.push_back(plot.log_x ? std::log10(s.x[i]) : s.x[i]);
      y.push_back(s.y[i]);
      err.push_back(s.y_err.empty() || !std::isfinite(s.y_err[i]) ? 0.0 : std::fabs(s.y_err[i]));
    }
    const auto n = static_cast<PLINT>(x.size());
    pls.col0(colour);
    if (!s.y_err.empty()) {
      std::vector<PLFLT> bx, lo, hi;  // only the bars with a length
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (!(err[i] > 0.0)) continue;
        bx.push_back(x[i]);
        lo.push_back(y[i] - err[i]);
        hi.push_back(y[i] + err[i]);
      }
      pls.width(1.5);
      pls.smin(0.0, 2.5);  // error-bar cap length
      if (!bx.empty()) pls.erry(static_cast<PLINT>(bx.size()), bx.data(), lo.data(), hi.data());
    }
    if (s.line && n > 1) {
      pls.width(s.markers ? 1.8 : 1.6);
      pls.lsty(style);
      pls.line(n, x.data(), y.data());
      pls.lsty(1);
    }
    if (s.markers) {
      constexpr int kSides = 24;
      constexpr double kRadiusMm = 1.3;
      for (std::size_t i = 0; i < x.size(); ++i) {
        std::array<PLFLT, kSides> cx{}, cy{};
        for (int j = 0; j < kSides; ++j) {
          const double a = 2.0 * std::numbers::pi * j / kSides;
          cx[static_cast<std::size_t>(j)] = x[i] + kRadiusMm * mm_x * std::cos(a);
          cy[static_cast<std::size_t>(j)] = y[i] + kRadiusMm * mm_y * std::sin(a);
        }
        pls.fill(kSides, cx.data(), cy.data());
      }
    }
    if (s.values) {
      pls.col0(kBlack);
      pls.schr(0.0, 0.95);
      for (std::size_t i = 0; i < x.size(); ++i) {
        // right of the point, or left of it near the right edge
        const bool left = x[i] > xr.lo + 0.8 * (xr.hi - xr.lo);
        pls.ptex(x[i] + (left ? -2.2 : 2.2) * mm_x, y[i] + 1.6 * mm_y, 1.0, 0.0, left ? 1.0 : 0.0,
                 value_text(y[i]).c_str());
      }
      pls.schr(0.0, 1.15);
    }
  }

  // Legend outside the frame, top right (or inside the frame, top right).
  std::vector<const Series*> in_legend;
  for (const Series& s : plot.series) {
    if (!s.label.empty()) in_legend.push_back(&s);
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
      const auto idx = static_cast<std::size_t>(in_legend[k] - plot.series.data());
      line_colors[k] = kFirstSeries + static_cast<PLINT>(idx % kSeriesRgb.size());
      line_styles[k] = 1 + static_cast<PLINT>((idx / kSeriesRgb.size()) % 8);
      texts.push_back(pl_text(in_legend[k]->label));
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

/// Adds <title> and <desc> right after the root <svg ...> tag.
Result<std::string> annotate_svg(std::string svg, const Plot& plot) {
  const std::size_t root = svg.find("<svg");
  std::size_t close = root == std::string::npos ? std::string::npos : svg.find('>', root);
  if (close == std::string::npos) {
    return make_error(Errc::io_error,
                      fmt::format("plot '{}': the SVG driver wrote no <svg> element", plot.title));
  }
  std::string desc = "x axis: " + plot.x_label + "; y axis: " + plot.y_label;
  std::string labels;
  for (const Series& s : plot.series) {
    if (!s.label.empty()) labels += (labels.empty() ? "" : ", ") + s.label;
  }
  if (!labels.empty()) desc += "; series: " + labels;
  // cairo sizes the page in pt; in px it opens at the PNG's size (the
  // viewBox is the same, so only the default display size changes).
  for (const std::string_view attr : {"width=\"", "height=\""}) {
    const std::size_t a = svg.find(attr, root);
    const std::size_t e = a == std::string::npos ? std::string::npos : svg.find('"', a + attr.size());
    if (e != std::string::npos && e < close && e >= 2 && svg.compare(e - 2, 2, "pt") == 0) {
      svg.erase(e - 2, 2);
      close -= 2;
    }
  }
  svg.insert(close + 1,
             "\n<title>" + xml_escape(plot.title) + "</title>\n<desc>" + xml_escape(desc) + "</desc>");
  return svg;
}

}  // namespace

Result<std::string> render(const Plot& plot, PlotFormat f) {
  auto ext = data_extent(plot);
  if (!ext) return std::move(ext).error();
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
    pls.scol0(kWhite, 255, 255, 255);
    pls.scol0(kBlack, 0, 0, 0);
    pls.scol0(kGrid, 222, 222, 222);
    pls.scol0(kMidGrey, 140, 140, 140);
    for (std::size_t k = 0; k < kSeriesRgb.size(); ++k) {
      pls.scol0(kFirstSeries + static_cast<PLINT>(k), kSeriesRgb[k][0], kSeriesRgb[k][1], kSeriesRgb[k][2]);
    }
    draw(pls, plot, *ext);
  }  // ~plstream: plend1 finishes the page and closes `out`
  std::string bytes(buf.data == nullptr ? "" : std::string(buf.data, buf.size));
  if (bytes.empty())
    return make_error(Errc::io_error,
                      fmt::format("plot '{}': the {} driver wrote nothing", plot.title, format_name(f)));
  if (f == PlotFormat::svg) return annotate_svg(std::move(bytes), plot);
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

std::string inline_svg(std::string_view svg, std::string_view id_prefix) {
  std::string s(svg);
  auto replace_all = [&s](std::string_view from, std::string_view to) {
    std::size_t pos = 0;
    while ((pos = s.find(from, pos)) != std::string::npos) {
      s.replace(pos, from.size(), to);
      pos += to.size();
    }
  };
  if (const std::size_t root = s.find("<svg"); root != std::string::npos) s.erase(0, root);  // the XML prolog
  replace_all(" xmlns=\"http://www.w3.org/2000/svg\"", "");
  replace_all(" xmlns:xlink=\"http://www.w3.org/1999/xlink\"", "");
  replace_all("xlink:href=\"#", "href=\"#");
  replace_all("id=\"", fmt::format("id=\"{}", id_prefix));
  replace_all("href=\"#", fmt::format("href=\"#{}", id_prefix));
  replace_all("url(#", fmt::format("url(#{}", id_prefix));
  // Size by CSS: drop the root's fixed width/height (in pt), keep the viewBox.
  const std::size_t close = s.find('>');
  if (close != std::string::npos) {
    std::string root = s.substr(0, close);
    for (std::string_view attr : {" width=\"", " height=\""}) {
      const std::size_t a = root.find(attr);
      if (a == std::string::npos) continue;
      const std::size_t e = root.find('"', a + attr.size());
      if (e != std::string::npos) root.erase(a, e + 1 - a);
    }
    s = root + " role=\"img\"" + s.substr(close);
  }
  return s;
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
