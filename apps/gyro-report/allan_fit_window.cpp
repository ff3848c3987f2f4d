// gyro-report allan's fit window and fit report (see allan_fit_window.h).
#include "allan_fit_window.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>

#include "gyro/noise_term_names.h"
#include "gyro/stream_filter.h"

namespace gyro::report {

void add_filter_options(CLI::App& app, const std::shared_ptr<FilterArgs>& args) {
  app.add_option_function<double>(
         "--bandwidth-hz", [args](double v) { args->bandwidth_hz = v; },
         "the sensor's low-pass bandwidth, Hz (e.g. 98 for an MPU6050 at DLPF_CFG 2), for files that do not "
         "state it: below 9.47/HZ s, where the filter bends the curve, the fit gives the white noise the "
         "filter's "
         "shape (on --resample bins it leaves those taus out); our streams' "
         "'# dlpf_bandwidth_hz' line does this by itself")
      ->type_name("HZ")
      ->check(CLI::PositiveNumber);
}

Result<FitFilter> fit_filter(std::span<const std::string> files, const FilterArgs& args) {
  FitFilter f;
  if (args.bandwidth_hz) {
    f.bandwidth_hz = *args.bandwidth_hz;
    f.from = "--bandwidth-hz";
  } else {
    std::vector<std::string> without;
    for (const std::string& file : files) {
      auto s = read_stream_filter(file);
      if (!s) return std::move(s).error();
      if (!*s) {
        without.push_back(file);
        continue;
      }
      const StreamFilter& sf = **s;
      if (f.bandwidth_hz && *f.bandwidth_hz != sf.bandwidth_hz) {
        f.notes.push_back(
            fmt::format("{} states a filter of {:g} Hz, another file {:g} Hz: the fit takes the "
                        "lower one's bend",
                        file, sf.bandwidth_hz, *f.bandwidth_hz));
      }
      if (!f.bandwidth_hz || sf.bandwidth_hz < *f.bandwidth_hz) {
        f.bandwidth_hz = sf.bandwidth_hz;
        f.from = sf.dlpf_cfg ? fmt::format("the file header, dlpf_cfg {}", *sf.dlpf_cfg)
                             : std::string("the file header");
      }
    }
    if (f.bandwidth_hz && !without.empty()) {
      std::string names;
      for (const std::string& w : without) names += (names.empty() ? "" : ", ") + w;
      f.notes.push_back(
          fmt::format("{} state(s) no filter: taken as the others' {:g} Hz", names, *f.bandwidth_hz));
    }
  }
  if (f.bandwidth_hz) f.bend_tau_s = filter_bend_tau_s(*f.bandwidth_hz);
  return f;
}

NoiseFitOptions fit_options_for_filter(const FitFilter& filter, double tau0_s, BelowBend below,
                                       NoiseFitOptions base) noexcept {
  if (!filter.bandwidth_hz) return base;
  if (below == BelowBend::shaped) {
    base.white_filter = {*filter.bandwidth_hz, tau0_s};
  } else {
    base.tau_min_s = std::max(base.tau_min_s, filter.bend_tau_s);
  }
  return base;
}

FitReport fit_report(const AllanCurve& curve, const NoiseFit& fit, const NoiseFitOptions& options,
                     const FitFilter& filter) {
  FitReport r;
  r.filter = filter;
  r.check = check_short_tau_end(curve.points, fit, options);
  r.points = fit.points_used;
  r.reduced_chi2 = fit.reduced_chi2;
  r.tau0_s = curve.tau0_s;
  r.white_filter = options.white_filter;
  if (filter.bandwidth_hz)
    r.white_level_factor = point_sampled_white_factor(*filter.bandwidth_hz, curve.tau0_s);
  for (const AllanPoint& p : curve.points) {
    if (p.tau_s < filter.bend_tau_s) ++r.taus_below_bend;
    if (!options.in_window(p.tau_s)) continue;
    if (r.tau_first_s == 0) r.tau_first_s = p.tau_s;
    r.tau_last_s = p.tau_s;
  }
  return r;
}

std::string fit_window_text(const FitReport& r) {
  std::string s = fmt::format("fit: over tau {:.4g} .. {:.4g} s ({} points), reduced chi^2 {:.3g}",
                              r.tau_first_s, r.tau_last_s, r.points, r.reduced_chi2);
  if (r.filter.bandwidth_hz) {
    s += fmt::format(
        "; the {:g} Hz low-pass ({}) bends the curve below {:.3g} s: {} tau(s) there {}",
        *r.filter.bandwidth_hz, r.filter.from, r.filter.bend_tau_s, r.taus_below_bend,
        r.white_filter.known() ? "fitted with the filter's shape of the white noise" : "left out");
    // Read every tau0 without averaging, the filter's output aliases.
    if (r.white_level_factor > 1.005) {
      s += fmt::format("; read every {:.3g} s, its white noise shows {:.3g} times the sensor's density in N",
                       r.tau0_s, r.white_level_factor);
    }
  } else {
    s += "; no filter stated (--bandwidth-hz)";
  }
  return s;
}

std::string unreliable_warning(const FitReport& r) {
  const std::string remedy =
      r.filter.bandwidth_hz
          ? std::string(
                "fit a narrower window with '--fit-tau-min S' / '--fit-tau-max S', or leave out terms the "
                "record cannot show with '--fit'")
          : std::string(
                "fit above the filter with '--fit-tau-min S' (S = 9.47/B s for a first-order low-pass of "
                "bandwidth B Hz), or give the bandwidth with '--bandwidth-hz HZ'");
  return fmt::format("the noise terms are unreliable: {}; remedy: {}", r.check.reason, remedy);
}

std::string term_value_text(const NoiseFit& fit, NoiseTerm term, double value, std::string_view unit) {
  const auto i = static_cast<std::size_t>(term);
  if (fit.resolved[i]) return fmt::format("{:.6g} {}", value, unit);
  if (term == NoiseTerm::gauss_markov && !fit.gauss_markov_left_out.empty())
    return fmt::format("not resolved (0 {}: {})", unit, fit.gauss_markov_left_out);
  if (fit.not_leading[i])
    return fmt::format(
        "not resolved (0 {}: it leads the model at no tau with {:g} or more degrees of freedom)", unit,
        NoiseFitOptions{}.lead_min_edf);
  return fmt::format("not resolved (0 {}: below what the data can see)", unit);
}

std::string standard_errors_text(const NoiseFit& fit, std::string_view (*unit)(NoiseTerm)) {
  constexpr std::array<const char*, kNoiseTermCount> kName{"Q", "N", "B", "K", "R", "Gauss-Markov sd"};
  std::string s;
  for (std::size_t i = 0; i < kNoiseTermCount; ++i) {
    if (!fit.resolved[i]) continue;
    s += fmt::format("{}{} +- {:.2g} {}", s.empty() ? "" : ", ", kName[i], fit.standard_error[i],
                     unit(static_cast<NoiseTerm>(i)));
  }
  return "fit: standard errors: " + (s.empty() ? std::string("none (no term resolved)") : s);
}

nlohmann::ordered_json gauss_markov_fit_json(const NoiseFit& fit) {
  return {{"left_out", fit.gauss_markov_left_out.empty()
                           ? nlohmann::ordered_json(nullptr)
                           : nlohmann::ordered_json(fit.gauss_markov_left_out)}};
}

nlohmann::ordered_json fit_report_json(const FitReport& r) {
  using nlohmann::ordered_json;
  ordered_json o;
  o["tau_min_s"] = r.tau_first_s;
  o["tau_max_s"] = r.tau_last_s;
  o["taus_below_filter_bend"] = r.taus_below_bend;
  o["filter"] =
      r.filter.bandwidth_hz
          ? ordered_json{{"bandwidth_hz", *r.filter.bandwidth_hz},
                         {"bend_tau_s", r.filter.bend_tau_s},
                         {"white_level_factor", r.white_level_factor},
                         {"below_bend", r.white_filter.known() ? "filtered_white_shape" : "left_out"},
                         {"from", r.filter.from}}
          : ordered_json(nullptr);
  o["reliable"] = r.check.reliable;
  o["unreliable_reason"] = r.check.reliable ? ordered_json(nullptr) : ordered_json(r.check.reason);
  return o;
}

}  // namespace gyro::report
