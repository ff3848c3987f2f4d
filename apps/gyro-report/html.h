// gyro-report's HTML report: one self-contained page (the tables, the notes
// and the figures as inline SVG; styles inline; no script, no network, no
// other file) that any browser opens from disk.
#pragma once

#include <string>
#include <vector>

#include "gyro/campaign.h"
#include "recommend_command.h"
#include "report.h"

namespace gyro::report {

/// A figure ready for the page.
struct HtmlFigure {
  std::string stem;     ///< the figure's file stem ("yaw_n10", "average_slope", "max_slope")
  std::string caption;  ///< one sentence under it (plain text; escaped here)
  std::string svg;      ///< an inline <svg> element (svg_markup.h inline_svg())
};

/// The page: a headline (the reductions), the summary over N with Fig. 8
/// and 9, then one section per N with its table and its yaw figure (matched
/// by stem "yaw_n<N>"), then `notes` (plain text, one paragraph each) and how
/// the numbers are computed. All text is HTML-escaped.
/// With `prediction` (gyro-report --predict; its rows in the order of the
/// conditions), the summary is followed by a table of measured against
/// predicted slopes per N and where the noise terms came from.
std::string format_html(const Campaign& c, const OutputOptions& opt, const std::vector<HtmlFigure>& figures,
                        const std::vector<std::string>& notes, const ReportPrediction* prediction = nullptr);

}  // namespace gyro::report
