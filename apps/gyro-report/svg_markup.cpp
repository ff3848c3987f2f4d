// SVG post-processing for gyro-report (see svg_markup.h): the accessible
// <title>/<desc> of a rendered figure, and the figure made fit to inline in
// the HTML report.
#include "svg_markup.h"

#include <fmt/format.h>

#include <tuple>

#include "escape.h"

namespace gyro::report {

Result<std::string> annotate_svg(std::string svg, const Plot& plot, const std::vector<std::string>& x_ticks,
                                 const std::vector<std::string>& y_ticks) {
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
  for (const auto& [name, ticks, log] :
       {std::tuple{"x", &x_ticks, plot.log_x}, std::tuple{"y", &y_ticks, plot.log_y}}) {
    if (!log || ticks->empty()) continue;
    std::string list;
    for (const std::string& t : *ticks) list += (list.empty() ? "" : ", ") + t;
    desc += fmt::format("; {} axis (log) ticks: {}", name, list);
  }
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
