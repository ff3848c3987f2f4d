// SVG post-processing for gyro-report: what render() adds to the SVG
// cairo writes (a <title> and a <desc> for screen readers and searches), and
// a rendered SVG made fit to inline in the HTML report.
//
//   auto svg = render(plot, PlotFormat::svg);             // plot_renderer.h
//   page += inline_svg(*svg, "average_slope-");           // ids kept unique
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "gyro/result.h"
#include "plot_renderer.h"

namespace gyro::report {

/// Adds a <title> (the plot's title) and a <desc> (the axis labels, the
/// series' legend labels, and on a log axis its tick labels `x_ticks` /
/// `y_ticks`, plain text such as "10^-2") right after the root <svg ...> tag
/// of `svg`, XML-escaped, and relabels the root's pt size as px. io_error
/// when `svg` has no <svg> element.
Result<std::string> annotate_svg(std::string svg, const Plot& plot, const std::vector<std::string>& x_ticks,
                                 const std::vector<std::string>& y_ticks);

/// Turns a standalone SVG from render() into an element to inline in HTML:
/// drops the XML prolog and the namespace declarations (HTML knows them),
/// makes xlink:href plain href, prefixes every id (and its references) with
/// `id_prefix` so that several figures on one page do not collide, and lets
/// CSS size it (the viewBox keeps its shape).
std::string inline_svg(std::string_view svg, std::string_view id_prefix);

}  // namespace gyro::report
