// gyro-report allan --plot: the log-log figure of the curves (their
// confidence intervals as bars), the fitted model and, for one curve, each
// resolved term alone; drawn by plot_renderer.h.
//
//   auto format = plot_format_of_path("allan.svg");  // PlotFormat::svg
//   for (const auto& [path, plot] : allan_figures(results, "allan.svg", 0.683))
//     write_output(path, *render(plot, *format));
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "allan_column.h"
#include "gyro/result.h"
#include "plot_renderer.h"

namespace gyro::report {

/// The figure of `results` (at least one): one curve: its points, the fit
/// ("fit") and every resolved term's line, clipped to a decade below the
/// lowest point; several: each column's points and fit in a colour of its
/// own, named by the column. Intervals at `confidence` (the legend says it).
[[nodiscard]] Plot allan_plot(const std::vector<ColumnResult>& results, double confidence);

/// allan's figures of `results` (at least one), each with its file: the
/// gyro columns' (or the yaw angle's) at `plot_path`, the accelerometer
/// columns' in a figure of their own (allan_imu.h) at `plot_path`, or
/// beside it (accel_plot_path()) when there is a gyro figure too.
[[nodiscard]] std::vector<std::pair<std::string, Plot>> allan_figures(
    const std::vector<ColumnResult>& results, const std::string& plot_path, double confidence);

/// The figure's format from the extension of `path` (png, svg or pdf, any
/// case), or an Errc::invalid_argument error naming --plot and `path`.
Result<PlotFormat> plot_format_of_path(const std::string& path);

}  // namespace gyro::report
