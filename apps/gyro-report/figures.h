// gyro-report's figures: the paper's Fig. 3-9 drawn with plplot's cairo
// drivers (pngcairo, svgcairo, pdfcairo), one renderer for all formats.
//
// Two layers. A Plot is plain data: a title, axis labels with units, and
// series (points, optional error bars, a legend label); campaign_figures()
// builds the paper's figures as Plots from the campaign and the decimated
// yaw traces:
//   - Fig. 3-7: yaw (deg) against time (s), one figure per N, every round
//     overlaid, a legend by round (file yaw_n<N>.<ext>). The paper's numbers
//     (3..7) are used when N is one of its 10, 50, 100, 500, 1000.
//   - Fig. 8: average drift slope (deg/s) against N, error bars of one
//     standard error, log N axis (average_slope.<ext>).
//   - Fig. 9: maximum drift slope (deg/s) against N, log N axis
//     (max_slope.<ext>).
//   overlay_prediction() adds the predicted mean (Fig. 8) and expected
//   maximum (Fig. 9) from gyro/prediction.h as a second series.
// render() draws one Plot in one format into memory: a white page 1000 x 680
// (pixels for PNG and SVG, points for PDF), black axes, a light grid and the
// Okabe-Ito colour-blind-safe palette (plplot's default is a black page with
// red lines). Text is drawn by pango through cairo (DejaVu Sans on Debian),
// so every format looks the same; cairo's SVG draws glyphs as paths, so
// render() adds a <title> and a <desc> (title, axis labels, legend) to every
// SVG for screen readers and searches.
//
// plplot calls exit() on internal errors; the renderer keeps it away from
// them (finite data, non-empty ranges, its own memory stream, no file names).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/campaign.h"
#include "gyro/result.h"
#include "report.h"

namespace gyro::report {

/// A figure file format.
enum class PlotFormat { png, svg, pdf };

/// "png", "svg" or "pdf" (also the file extension).
std::string_view format_name(PlotFormat f) noexcept;

/// Parses a comma-separated list of formats ("png,svg,pdf", any order and
/// case, no repeats). invalid_argument naming the bad entry.
Result<std::vector<PlotFormat>> parse_plot_formats(std::string_view list);

/// One data series of a plot.
struct Series {
  std::string label;          ///< legend text (empty: not in the legend)
  std::vector<double> x;      ///< abscissae, in the plot's x unit
  std::vector<double> y;      ///< ordinates, in the plot's y unit
  std::vector<double> y_err;  ///< half-length of a vertical error bar per point (empty: none)
  bool line = true;           ///< join the points
  bool markers = false;       ///< a filled circle on every point
  bool values = false;        ///< print each y value next to its point
};

/// A figure as data: what render() draws.
struct Plot {
  std::string title;         ///< one line over the plot
  std::string x_label;       ///< with its unit, e.g. "Time t (s)"
  std::string y_label;       ///< with its unit, e.g. "Yaw (deg)"
  bool log_x = false;        ///< log10 x axis, ticks labelled at every distinct x of the data
  bool y_from_zero = false;  ///< the y range includes 0
  bool zero_line = false;    ///< a dashed line at y = 0
  bool legend_inside = false;  ///< the legend in the frame's top right corner (else outside, right)
  std::vector<Series> series;
};

/// A figure of the report: its file stem, a caption for the HTML page, the plot.
struct Figure {
  std::string stem;     ///< file name without extension, e.g. "yaw_n10"
  std::string caption;  ///< one sentence saying what it shows
  Plot plot;
};

/// The paper's figures for `c`: Fig. 3-7 from `traces` (one per N that has
/// traces; none when `traces` is empty, e.g. with --rounds), then Fig. 8 and 9.
std::vector<Figure> campaign_figures(const Campaign& c, const std::vector<RunTrace>& traces);

/// A prediction to draw over Fig. 8 and 9 (gyro-report --predict).
struct PredictionOverlay {
  std::string model;                     ///< short model name for the legend, e.g. "datasheet"
  int rounds = 5;                        ///< rounds of the expected maximum
  std::vector<double> samples;           ///< N
  std::vector<double> mean_dps;          ///< predicted mean slope per N, deg/s
  std::vector<double> expected_max_dps;  ///< predicted E[max over rounds] per N, deg/s (empty: none)
};

/// Adds `p` to the figures "average_slope" (the predicted mean) and
/// "max_slope" (the predicted expected maximum) as a line labelled
/// "predicted (model ...)", labels the measured series "measured (...)" and
/// puts the legend inside the frame. Other figures are untouched;
/// an overlay whose lengths do not match its samples is ignored for that figure.
void overlay_prediction(std::vector<Figure>& figures, const PredictionOverlay& p);

/// Draws `plot` as a complete file in format `f` (the bytes of the PNG, SVG
/// or PDF). invalid_argument for a plot with no finite point or mismatched
/// series lengths; io_error if the in-memory stream cannot be made.
Result<std::string> render(const Plot& plot, PlotFormat f);

/// Renders every figure in every format into `dir` (created when missing)
/// as <stem>.<ext>; returns the files written, in order. io_error naming the
/// directory or file that cannot be made; render()'s errors.
Result<std::vector<std::filesystem::path>> write_figures(const std::filesystem::path& dir,
                                                         const std::vector<Figure>& figures,
                                                         const std::vector<PlotFormat>& formats);

/// Turns a standalone SVG from render() into an element to inline in HTML:
/// drops the XML prolog and the namespace declarations (HTML knows them),
/// makes xlink:href plain href, prefixes every id (and its references) with
/// `id_prefix` so that several figures on one page do not collide, and lets
/// CSS size it (the viewBox keeps its shape).
std::string inline_svg(std::string_view svg, std::string_view id_prefix);

}  // namespace gyro::report
