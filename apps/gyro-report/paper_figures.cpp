// The paper's figures as data (see paper_figures.h): Fig. 3-9 from the
// campaign and the yaw traces, and the --predict overlay on Fig. 8 and 9.
#include "paper_figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

namespace gyro::report {
namespace {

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

}  // namespace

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
  // Both on a log N axis ticked at the N measured, y from 0, points
  // marked and labelled with their values.
  auto slope_against_n = [](std::string stem, std::string title, std::string y_label) {
    Figure f;
    f.stem = std::move(stem);
    f.plot.title = std::move(title);
    f.plot.x_label = "Samples for the bias estimate, N (log scale)";
    f.plot.y_label = std::move(y_label);
    f.plot.log_x = true;
    f.plot.x_ticks_at_data = true;
    f.plot.y_from_zero = true;
    return f;
  };
  auto marked = [](std::string label) {
    Series se;
    se.label = std::move(label);
    se.markers = true;
    se.values = true;
    return se;
  };
  Figure avg = slope_against_n("average_slope", "Average drift slope against N (paper Fig. 8)",
                               "Average drift slope (deg/s)");
  Series a = marked("Average of the rounds +- 1 standard error");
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

  Figure mx = slope_against_n("max_slope", "Maximum drift slope against N (paper Fig. 9)",
                              "Maximum drift slope (deg/s)");
  Series m = marked("Largest slope of the rounds");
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
    const std::vector<double>& lo = avg ? p.mean_low_dps : p.max_low_dps;
    const std::vector<double>& hi = avg ? p.mean_high_dps : p.max_high_dps;
    const bool band = lo.size() == y.size() && hi.size() == y.size() &&
                      std::any_of(lo.begin(), lo.end(), [](double v) { return std::isfinite(v); });
    if (!fig.plot.series.empty()) {
      Series& measured = fig.plot.series.front();
      measured.label = avg ? (measured.y_err.empty() ? "measured (mean)" : "measured (mean +- 1 SE)")
                           : "measured (largest round)";
      measured.colour = 0;  // its colour without the prediction
    }
    fig.plot.legend_inside = true;
    Series s;
    const std::string rounds = fmt::format("{} round{}", p.rounds, p.rounds == 1 ? "" : "s");
    if (avg) {
      s.label = band ? fmt::format("predicted ({}): mean +- 1 SE of {}", p.model, rounds)
                     : fmt::format("predicted ({}): mean", p.model);
    } else {
      s.label = band ? fmt::format("predicted ({}): max of {}, {:.0f}-{:.0f} % band", p.model, p.rounds,
                                   100 * p.max_low_probability, 100 * p.max_high_probability)
                     : fmt::format("predicted ({}): expected max of {}", p.model, p.rounds);
    }
    s.colour = 1;
    s.x = p.samples;
    s.y = y;
    s.markers = true;
    if (band) {
      s.band = true;
      s.y_low = lo;
      s.y_high = hi;
    }
    // Behind the measured points: the prediction goes first.
    fig.plot.series.insert(fig.plot.series.begin(), std::move(s));
    if (avg) {
      fig.caption += fmt::format(
          " The line is the predicted mean slope from the noise model ({}; closed form){}.", p.model,
          band ? fmt::format("; the shaded band is the mean +- the standard error of an average over {} "
                             "(the closed form's standard deviation of one run's slope / sqrt({})), the "
                             "spread the measured average should show",
                             rounds, p.rounds)
               : "");
    } else {
      fig.caption += fmt::format(
          " The line is the predicted expected maximum over {} from the noise model ({}; Monte Carlo){}.",
          rounds, p.model,
          band ? fmt::format(
                     "; the shaded band holds the maximum of {} with {:.0f} % probability (its {:.0f} % "
                     "to {:.0f} % quantiles)",
                     rounds, 100 * (p.max_high_probability - p.max_low_probability),
                     100 * p.max_low_probability, 100 * p.max_high_probability)
               : "");
    }
  }
}

}  // namespace gyro::report
