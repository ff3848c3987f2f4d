// The paper's figures as data (plot_renderer.h's Plots), from the campaign
// and the decimated yaw traces:
//   - Fig. 3-7: yaw (deg) against time (s), one figure per N, every round
//     overlaid, a legend by round (file yaw_n<N>.<ext>). The paper's numbers
//     (3..7) are used when N is one of its 10, 50, 100, 500, 1000.
//   - Fig. 8: average drift slope (deg/s) against N, error bars of one
//     standard error, log N axis labelled at every N (average_slope.<ext>).
//   - Fig. 9: maximum drift slope (deg/s) against N, log N axis
//     (max_slope.<ext>).
// overlay_prediction() adds the prediction from gyro/prediction.h as a
// shaded band with its centre line, behind the measured points: on Fig. 8
// the predicted mean +- the standard error of a `rounds`-run average, on
// Fig. 9 the expected maximum over `rounds` runs inside the 10-90 % range of
// that maximum.
//
//   auto figures = campaign_figures(campaign, traces);
//   overlay_prediction(figures, overlay);       // with --predict
//   write_figures("out/figures", figures, {PlotFormat::svg});
#pragma once

#include <string>
#include <vector>

#include "gyro/campaign.h"
#include "plot_renderer.h"
#include "report.h"

namespace gyro::report {

/// The paper's figures for `c`: Fig. 3-7 from `traces` (one per N that has
/// traces; none when `traces` is empty, e.g. with --rounds), then Fig. 8 and 9.
std::vector<Figure> campaign_figures(const Campaign& c, const std::vector<RunTrace>& traces);

/// A prediction to draw over Fig. 8 and 9 (gyro-report --predict). Every
/// vector is per N, in the order of `samples`; a band edge that is NaN
/// leaves that N out of the band.
struct PredictionOverlay {
  std::string model;                     ///< short model name for the legend, e.g. "datasheet"
  int rounds = 5;                        ///< rounds of the average and of the maximum
  std::vector<double> samples;           ///< N
  std::vector<double> mean_dps;          ///< predicted mean slope per N, deg/s
  std::vector<double> mean_low_dps;      ///< mean band's lower edge, deg/s (empty: no band)
  std::vector<double> mean_high_dps;     ///< mean band's upper edge, deg/s (empty: no band)
  std::vector<double> expected_max_dps;  ///< predicted E[max over rounds] per N, deg/s (empty: none)
  std::vector<double> max_low_dps;   ///< lower edge of the maximum's band (e.g. 10 %), deg/s (empty: no band)
  std::vector<double> max_high_dps;  ///< upper edge (e.g. 90 %), deg/s (empty: no band)
  double max_low_probability = 0.1;  ///< the quantile max_low_dps is, for the legend
  double max_high_probability = 0.9;  ///< the quantile max_high_dps is
};

/// Adds `p` to the figures "average_slope" (the predicted mean, in the band
/// of mean +- the standard error of a `rounds`-run average) and "max_slope"
/// (the predicted expected maximum, in its quantile band) as a series drawn
/// behind the measured points, with a legend entry saying what the line and
/// the band are; labels the measured series "measured (...)" and puts the
/// legend inside the frame. Other figures are untouched; an overlay whose
/// line does not match its samples in length is ignored for that figure,
/// and band edges that do not match leave the line without a band.
void overlay_prediction(std::vector<Figure>& figures, const PredictionOverlay& p);

}  // namespace gyro::report
