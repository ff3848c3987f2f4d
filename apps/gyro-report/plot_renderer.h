// gyro-report's plot renderer: a figure as plain data (a Plot: a title,
// axis labels with units, series of points with optional error bars or a
// band and a legend label) drawn by plplot's cairo drivers into PNG, SVG or
// PDF, one renderer for all formats. paper_figures.h builds the paper's
// figures as Plots; allan_command.cpp its Allan plot. How the figures look
// and why plplot: docs/report.md.
//
//   Plot p;
//   p.title = "Drift";  p.x_label = "Time t (s)";  p.y_label = "Yaw (deg)";
//   p.series.push_back({.label = "round 1", .x = {0, 1, 2}, .y = {0, 0.1, 0.3}});
//   auto svg = render(p, PlotFormat::svg);  // the bytes of a whole SVG file
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/result.h"

namespace gyro::report {

/// A figure file format.
enum class PlotFormat { png, svg, pdf };

/// "png", "svg" or "pdf" (also the file extension).
std::string_view format_name(PlotFormat f) noexcept;

/// The format format_name() calls `name`, in any case ("SVG"); nullopt for
/// anything else (no blanks are trimmed).
std::optional<PlotFormat> plot_format_named(std::string_view name) noexcept;

/// Parses a comma-separated list of formats ("png,svg,pdf", any order and
/// case, no repeats). invalid_argument naming the bad entry.
Result<std::vector<PlotFormat>> parse_plot_formats(std::string_view list);

/// One data series of a plot. Values are in the axes' natural units (also
/// on a log axis: the renderer takes the log10).
struct Series {
  std::string label;          ///< legend text (empty: not in the legend)
  std::vector<double> x;      ///< abscissae, in the plot's x unit
  std::vector<double> y;      ///< ordinates, in the plot's y unit
  std::vector<double> y_err;  ///< half-length of a vertical error bar per point (empty: none)
  /// Lower and upper end per point of an asymmetric error bar, or of the
  /// band when `band` (both empty: none; else both as long as y, and y_err
  /// empty). A non-finite end leaves that point out of the bars or band.
  std::vector<double> y_low, y_high;
  /// Draw y_low..y_high as a shaded band (a tint of the series colour)
  /// behind every series, instead of as bars.
  bool band = false;
  int colour = -1;       ///< palette slot (0 = the first colour); -1: the series' position in the plot
  bool line = true;      ///< join the points
  bool markers = false;  ///< a filled circle on every point
  bool values = false;   ///< print each y value next to its point
};

/// A figure as data: what render() draws.
struct Plot {
  std::string title;    ///< one line over the plot
  std::string x_label;  ///< with its unit, e.g. "Time t (s)"
  std::string y_label;  ///< with its unit, e.g. "Yaw (deg)"
  /// Logarithmic x axis: decades labelled 10^k, minor ticks at 2..9 x 10^k,
  /// x <= 0 not drawn.
  bool log_x = false;
  bool log_y = false;  ///< logarithmic y axis, as log_x (y_from_zero and zero_line ignored)
  /// With log_x: a labelled tick at every distinct x of the data instead of the decades.
  bool x_ticks_at_data = false;
  bool y_from_zero = false;    ///< the y range includes 0
  bool zero_line = false;      ///< a dashed line at y = 0
  bool legend_inside = false;  ///< the legend in the frame's top right corner (else outside, right)
  std::vector<Series> series;
};

/// A figure of the report: its file stem, a caption for the HTML page, the plot.
struct Figure {
  std::string stem;     ///< file name without extension, e.g. "yaw_n10"
  std::string caption;  ///< one sentence saying what it shows
  Plot plot;
};

/// Draws `plot` as a complete file in format `f` (the bytes of the PNG, SVG
/// or PDF), in memory: a white page 1000 x 680 (pixels for PNG and SVG,
/// points for PDF) in the Okabe-Ito palette; every SVG also gets a <title>
/// and a <desc> (svg_markup.h) for screen readers. invalid_argument for a plot with no finite point (on a log axis:
/// no positive one), mismatched series lengths, or both y_err and
/// y_low/y_high on one series; io_error if the in-memory stream cannot be
/// made.
Result<std::string> render(const Plot& plot, PlotFormat f);

/// Renders every figure in every format into `dir` (created when missing)
/// as <stem>.<ext>; returns the files written, in order. io_error naming the
/// directory or file that cannot be made; render()'s errors.
Result<std::vector<std::filesystem::path>> write_figures(const std::filesystem::path& dir,
                                                         const std::vector<Figure>& figures,
                                                         const std::vector<PlotFormat>& formats);

}  // namespace gyro::report
