// gyro-report's HTML page (see html.h).
#include "html.h"

#include <fmt/format.h>

#include <optional>
#include <string>

#include "escape.h"
#include "gyro/version.h"

namespace gyro::report {
namespace {

std::string fixed(double v, int decimals) { return fmt::format("{:.{}f}", v, decimals); }

constexpr const char* kStyle = R"(
:root { color-scheme: light; }
body { font: 16px/1.5 "DejaVu Sans", "Segoe UI", Helvetica, Arial, sans-serif; color: #1d1d1f;
       background: #f4f5f7; margin: 0; }
main { max-width: 1100px; margin: 0 auto; padding: 24px 28px 48px; background: #fff; min-height: 100vh;
       box-shadow: 0 0 12px rgba(0,0,0,.06); }
h1 { font-size: 1.8em; margin: .2em 0 .1em; }
h2 { font-size: 1.35em; margin: 1.8em 0 .5em; padding-bottom: .2em; border-bottom: 2px solid #0072b2; }
p.sub { color: #555; margin-top: 0; }
.headline { display: flex; gap: 16px; flex-wrap: wrap; margin: 18px 0; }
.card { flex: 1 1 220px; border: 1px solid #d8dce3; border-radius: 8px; padding: 12px 16px; background: #fafbfc; }
.card .big { font-size: 1.9em; font-weight: bold; color: #0072b2; }
.card .what { color: #444; font-size: .92em; }
table { border-collapse: collapse; margin: 10px 0 6px; font-variant-numeric: tabular-nums; font-size: .95em; }
th, td { padding: 5px 12px; border-bottom: 1px solid #e3e6eb; }
th { background: #eef2f7; text-align: right; font-weight: 600; }
th:first-child, td:first-child, th.src { text-align: left; }
td { text-align: right; }
td.src { text-align: left; font-family: "DejaVu Sans Mono", monospace; font-size: .85em; color: #555; }
tbody tr:nth-child(even) { background: #f8f9fb; }
tr.agg td { font-weight: 600; background: #eef6fb; }
tr.flag td { background: #fde8e4; }
td.flag { color: #b0301c; font-weight: 600; text-align: left; }
figure { margin: 14px 0 22px; }
figure.wide { max-width: 900px; }
figure svg { width: 100%; height: auto; display: block; border: 1px solid #e3e6eb; border-radius: 4px; }
figcaption { color: #444; font-size: .92em; margin-top: 6px; }
.pair { display: grid; grid-template-columns: repeat(auto-fit, minmax(460px, 1fr)); gap: 18px; }
.note { background: #fff8e6; border-left: 4px solid #e69f00; padding: 8px 12px; margin: 10px 0; }
footer { margin-top: 2.5em; color: #555; font-size: .9em; border-top: 1px solid #e3e6eb; padding-top: .8em; }
code { font-family: "DejaVu Sans Mono", monospace; font-size: .9em; }
)";

std::string figure_html(const HtmlFigure& f, bool wide) {
  return fmt::format("<figure id=\"fig-{}\"{}>\n{}\n<figcaption>{}</figcaption>\n</figure>\n",
                     xml_escape(f.stem), wide ? " class=\"wide\"" : "", f.svg, xml_escape(f.caption));
}

const HtmlFigure* find_figure(const std::vector<HtmlFigure>& figures, std::string_view stem) {
  for (const HtmlFigure& f : figures) {
    if (f.stem == stem) return &f;
  }
  return nullptr;
}

}  // namespace

std::string format_html(const Campaign& c, const OutputOptions& opt, const std::vector<HtmlFigure>& figures,
                        const std::vector<std::string>& notes, const ReportPrediction* prediction) {
  const int d = opt.decimals;
  std::size_t run_count = 0;
  for (const Condition& cond : c.conditions) run_count += cond.runs.size();

  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += "<title>Gyro drift report</title>\n<style>" + std::string(kStyle) +
         "</style>\n</head>\n<body>\n<main>\n";
  out += "<h1>Gyro drift report</h1>\n";
  out += fmt::format(
      "<p class=\"sub\">Drift error |yaw &minus; target| of a still gyro, fitted against time for every run: "
      "{} "
      "run{} over {} value{} of N (samples averaged for the bias estimate).</p>\n",
      run_count, run_count == 1 ? "" : "s", c.conditions.size(), c.conditions.size() == 1 ? "" : "s");

  if (c.reduction) {
    const Reduction& r = *c.reduction;
    const Condition& lo = c.conditions.front();
    const Condition& hi = c.conditions.back();
    out += "<div class=\"headline\">\n";
    out += fmt::format(
        "<div class=\"card\"><div class=\"big\">{:.2f} %</div><div class=\"what\">lower average drift slope "
        "from "
        "N = {} ({} deg/s) to N = {} ({} deg/s)</div></div>\n",
        r.average_slope_percent, r.from_samples, fixed(lo.average.slope_dps, d), r.to_samples,
        fixed(hi.average.slope_dps, d));
    out += fmt::format(
        "<div class=\"card\"><div class=\"big\">{:.2f} %</div><div class=\"what\">lower maximum drift slope "
        "from "
        "N = {} ({} deg/s) to N = {} ({} deg/s)</div></div>\n",
        r.max_slope_percent, r.from_samples, fixed(lo.max_slope_dps, d), r.to_samples,
        fixed(hi.max_slope_dps, d));
    out += "</div>\n";
  }

  // Summary over N, with Fig. 8 and 9.
  out +=
      "<section id=\"summary\">\n<h2>Summary over N</h2>\n<table>\n<thead><tr><th>N</th><th>Runs</th>"
      "<th>Average slope (deg/s)</th><th>Standard error (deg/s)</th><th>Maximum slope "
      "(deg/s)</th></tr></thead>\n"
      "<tbody>\n";
  for (const Condition& cond : c.conditions) {
    out += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", cond.samples,
                       cond.runs.size(), fixed(cond.average.slope_dps, d),
                       cond.standard_error ? fixed(cond.standard_error->slope_dps, d) : "&ndash;",
                       fixed(cond.max_slope_dps, d));
  }
  out += "</tbody>\n</table>\n";
  if (prediction != nullptr) {
    out += fmt::format(
        "<table id=\"prediction\">\n<thead><tr><th>N</th><th>Measured average (deg/s)</th><th>Predicted mean "
        "(deg/s)</th><th>Mean band, +- 1 SE of {} rounds (deg/s)</th><th>Measured maximum (deg/s)</th>"
        "<th>Predicted E[max of {}] (deg/s)</th><th>Max band, {:.0f}-{:.0f} % (deg/s)</th></tr></thead>\n"
        "<tbody>\n",
        prediction->rounds, prediction->rounds, 100 * prediction->max_band_low_probability,
        100 * prediction->max_band_high_probability);
    auto band = [d](std::optional<double> lo, std::optional<double> hi) {
      return lo && hi ? fixed(*lo, d) + " &ndash; " + fixed(*hi, d) : std::string("&ndash;");
    };
    for (const Condition& cond : c.conditions) {
      for (const ReportPrediction::Row& r : prediction->rows) {
        if (r.samples != cond.samples) continue;
        out += fmt::format(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            cond.samples, fixed(cond.average.slope_dps, d), fixed(r.closed_form_mean_dps, d),
            band(r.mean_band_low_dps, r.mean_band_high_dps), fixed(cond.max_slope_dps, d),
            r.mc_expected_max_dps ? fixed(*r.mc_expected_max_dps, d) : "&ndash;",
            band(r.max_band_low_dps, r.max_band_high_dps));
      }
    }
    out += "</tbody>\n</table>\n";
    out +=
        "<p class=\"note\">" +
        xml_escape(fmt::format(
            "Predicted ({}): noise terms from {}; mean slope by the closed form{}, its band "
            "the mean +- the standard error of a {}-round average (the closed form's sd of one run / "
            "sqrt({})), which holds the average with 68 %; expected maximum over {} rounds by a Monte Carlo "
            "of {} runs{} (seed {}) of the same model, its band the {:.0f} % to {:.0f} % quantiles of "
            "that maximum, which holds it with {:.0f} % (+- {:.3f} / {:.3f} at its edges, 1 sd, from the "
            "finite runs); bias samples {:.4g} ms apart, {} readings {:.4g} ms apart ({}).",
            prediction->model, prediction->source,
            prediction->approximate ? " (approximate: bias instability as a random constant)" : "",
            prediction->rounds, prediction->rounds, prediction->rounds, prediction->mc_runs,
            prediction->mc_runs_automatic ? ", enough for that band" : " (--predict-runs)", prediction->seed,
            100 * prediction->max_band_low_probability, 100 * prediction->max_band_high_probability,
            100 * (prediction->max_band_high_probability - prediction->max_band_low_probability),
            prediction->max_band_low_coverage_sd, prediction->max_band_high_coverage_sd,
            prediction->sample_interval_s * 1e3, prediction->readings, prediction->reading_interval_s * 1e3,
            prediction->reading_interval_from_logs
                ? std::string("the logs' interval_ms")
                : "the paper's interval; " + prediction->reading_interval_note)) +
        "</p>\n";
  }
  const std::string rounding = rounding_note(c, d);
  if (!rounding.empty()) out += "<p class=\"note\">" + xml_escape(rounding) + "</p>\n";
  const HtmlFigure* avg = find_figure(figures, "average_slope");
  const HtmlFigure* mx = find_figure(figures, "max_slope");
  if (avg != nullptr || mx != nullptr) {
    out += "<div class=\"pair\">\n";
    if (avg != nullptr) out += figure_html(*avg, false);
    if (mx != nullptr) out += figure_html(*mx, false);
    out += "</div>\n";
  }
  out += "</section>\n";

  for (const std::string& n : notes) out += "<p class=\"note\">" + xml_escape(n) + "</p>\n";
  if (opt.stillness != nullptr && opt.stillness->any_stillness) {
    const auto flagged = opt.stillness->flagged();
    std::string which;
    for (const StillnessVerdict* v : flagged) {
      which += fmt::format("{}N = {} round {}", which.empty() ? "" : ", ", v->samples, v->round);
    }
    out += "<p class=\"note\" id=\"stillness\">" +
           xml_escape(flagged.empty() ? "No run has a moving calibration. " + stillness_rule_text()
                                      : fmt::format("{} run{} flagged for a moving calibration ({}). {}",
                                                    flagged.size(), flagged.size() == 1 ? "" : "s", which,
                                                    stillness_rule_text())) +
           "</p>\n";
  }

  // One section per N.
  for (const Condition& cond : c.conditions) {
    out += fmt::format("<section id=\"n{0}\">\n<h2>N = {0} ({1} run{2})</h2>\n", cond.samples,
                       cond.runs.size(), cond.runs.size() == 1 ? "" : "s");
    const bool still_cols = opt.stillness != nullptr && opt.stillness->any_stillness;
    out += "<table>\n<thead><tr><th>Round</th><th>Intercept (deg)</th><th>Slope (deg/s)</th><th>R&sup2;</th>";
    if (opt.with_sources) out += "<th>Points</th><th class=\"src\">Source</th>";
    if (still_cols) out += "<th>Stillness sd (deg/s)</th><th class=\"src\">Calibration</th>";
    out += "</tr></thead>\n<tbody>\n";
    for (const RunFit& r : cond.runs) {
      const StillnessVerdict* v = still_cols ? opt.stillness->find(cond.samples, r.round) : nullptr;
      const bool flagged = v != nullptr && v->flagged;
      out += fmt::format("<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{}</td>",
                         flagged ? " class=\"flag\"" : "", r.round, fixed(r.intercept_deg, d),
                         fixed(r.slope_dps, d), fixed(r.r2, d));
      if (opt.with_sources) {
        out += fmt::format("<td>{}</td><td class=\"src\">{}</td>",
                           r.points ? std::to_string(*r.points) : "&ndash;", xml_escape(r.source));
      }
      if (still_cols) {
        out += fmt::format("<td>{}</td><td class=\"flag\">{}</td>",
                           v && v->sd_dps ? fixed(*v->sd_dps, d) : "&ndash;",
                           flagged ? fmt::format("moved? {:.1f} &times; the others", v->ratio.value_or(0.0))
                                   : std::string());
      }
      out += "</tr>\n";
    }
    const std::string blanks =
        std::string(opt.with_sources ? "<td></td><td></td>" : "") + (still_cols ? "<td></td><td></td>" : "");
    out += fmt::format("<tr class=\"agg\"><td>Average</td><td>{}</td><td>{}</td><td>{}</td>{}</tr>\n",
                       fixed(cond.average.intercept_deg, d), fixed(cond.average.slope_dps, d),
                       fixed(cond.average.r2, d), blanks);
    if (cond.standard_error) {
      out +=
          fmt::format("<tr class=\"agg\"><td>Standard error</td><td>{}</td><td>{}</td><td>{}</td>{}</tr>\n",
                      fixed(cond.standard_error->intercept_deg, d), fixed(cond.standard_error->slope_dps, d),
                      fixed(cond.standard_error->r2, d), blanks);
    } else {
      out += "<tr class=\"agg\"><td>Standard error</td><td>&ndash;</td><td>&ndash;</td><td>&ndash;</td>" +
             blanks + "</tr>\n";
    }
    out += "</tbody>\n</table>\n";
    if (still_cols) {
      for (const StillnessVerdict* v : opt.stillness->flagged()) {
        if (v->samples == cond.samples) {
          out += "<p class=\"note flag\">" + xml_escape(stillness_sentence(*v) + ".") + "</p>\n";
        }
      }
    }
    if (const HtmlFigure* f = find_figure(figures, fmt::format("yaw_n{}", cond.samples)); f != nullptr) {
      out += figure_html(*f, true);
    }
    out += "</section>\n";
  }

  out += fmt::format(
      "<footer>Per run: ordinary least squares of the drift error |yaw &minus; target| (deg) on t (s): "
      "intercept "
      "(deg), slope (deg/s), R&sup2; = 1 &minus; SS<sub>res</sub>/SS<sub>tot</sub>. Per N: the average of "
      "the runs "
      "and the standard error = sample standard deviation (n &minus; 1) / &radic;n; the maximum slope. "
      "Reductions "
      "compare the smallest and the largest N. Made by gyro-report (libgyro {}).</footer>\n",
      xml_escape(gyro::version()));
  out += "</main>\n</body>\n</html>\n";
  return out;
}

}  // namespace gyro::report
