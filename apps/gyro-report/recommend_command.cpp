// gyro-report recommend / predict (see recommend_command.h).
#include "recommend_command.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cli_subcommand.h"
#include "gyro/log.h"
#include "gyro/noise_terms.h"
#include "gyro/predicted_table.h"
#include "gyro/prediction.h"
#include "gyro/sensor_model.h"
#include "gyro/temperature_record.h"
#include "gyro/text_escape.h"
#include "gyro/warm_up.h"
#include "gyro_apps/comma_list.h"
#include "gyro_apps/command_line.h"
#include "json_input.h"
#include "json_output.h"
#include "report.h"

namespace gyro::report {
namespace {

constexpr const char* kNoiseHelp =
    R"(Noise terms: --allan-json FILE (the output of 'gyro-report allan --json'),
else --rig-model (the virtual rig's sensor: white 0.005 deg/s/sqrt(Hz), a
Gauss-Markov bias instability of 0.004 deg/s over 30 s, rate random walk
5e-5 deg/s/sqrt(s)), else the datasheet (white noise 0.005 deg/s/sqrt(Hz)
only). --arw (deg/sqrt(h)), --bias-instability (deg/h) and --rrw
(deg/h/sqrt(h)) override one term of any of them. Bias instability B enters
the closed form as a random constant (approximate; said so in the output).
A Gauss-Markov bias (the rig model's, or the one an --allan-json file
states as gauss_markov_sd_dps and gauss_markov_tau_s in its noise_terms;
a file without them has none) enters exactly; --bias-instability replaces
it by the B given.
The Monte Carlo draws runs from the closed form's own model, exactly at the
reading times; by default as many as the 10-90 % band of the maximum over
--rounds needs (each edge's coverage within 0.02, 1 sd: 1079 runs for 5
rounds, 4279 for 20; docs/allan.md).

The DLPF is in the model: --dlpf-cfg (MPU6050 CONFIG.DLPF_CFG, default 2 =
98 Hz, the firmware's choice) sets the equivalent noise bandwidth B, so bias
samples closer than about 1/(4B) are correlated and more of them in the
same wait stop helping.)";

constexpr const char* kRecommendHelp =
    R"(gyro-report recommend: the N and sample interval to use for the bias.

Give --max-wait-s (the longest still wait you can ask for, e.g. 1 s on a
person) and/or --target-slope-dps (the drift slope to reach). With only the
wait: the smallest expected slope within it. With a target: the shortest
wait that reaches it (within --max-wait-s if given). Printed: N, the sample
interval and the wait; the expected slope (closed-form mean, and the Monte
Carlo mean and expected maximum over --rounds runs, with the band that
holds that maximum with 80 % probability); T* = sqrt(3) N/K, the
wait past which waiting longer stops helping (rate random walk K undoes what
white noise N averages away); the floor slope with an unlimited wait; and
for the same wait, the slope at each candidate interval with the interval
below which more samples stop helping (the DLPF's correlation).

--warmup FILE (an IMU stream with temp_c, 'gyro-capture stream --channels
gx,gy,gz,temp', started at power-on) adds how long to wait after power-on
before calibrating: the die temperature in bins of --warmup-bin-s seconds,
the warm-up curve T = T_final + A exp(-t/tau) fitted to them, and the wait
tau ln(|A| / tol) after which the curve stays within --warmup-tolerance-c
(tol) of T_final. 0 when every bin is within tol of the last (settled); a
wait past the record's end is said to be extrapolated; a record showing no
bend towards a final value gives no wait (record longer). Counted from the
record's first row: the time before it adds to the wait. With
--warmup-bias-tolerance-dps instead, tol is that bias tolerance over the
largest |k| the record's axes give (gyro-report temp's fit, bins of
--warmup-bin-s). --warmup alone gives only that (no noise terms needed).
docs/temperature.md.
)";

constexpr const char* kPredictHelp = R"(gyro-report predict: the slope the paper's protocol should measure.

For each N (--samples, default the paper's 10,50,100,500,1000) at the
sample interval --interval-s (default 5 ms), 4000 readings 15 ms apart:
the closed-form mean slope, the Monte Carlo mean and expected maximum over
5 rounds, beside the paper's measured average and maximum slopes (Tables
3-7) when N is one of its. --json adds the spreads gyro-report --predict
draws as bands: the closed form's sd of one run's slope, the mean +- the
standard error of a --rounds average, and the 10 % / 90 % quantiles of the
maximum over --rounds runs (docs/allan.md), with the Monte Carlo standard
error of each edge.
)";

/// The noise options both commands take.
struct NoiseOptions {
  std::string allan_json;
  bool rig_model = false;
  std::optional<double> arw_deg_rth, bi_deg_h, rrw_deg_h_rth;
  int dlpf_cfg = 2;
  bool no_dlpf = false;        ///< closed form: independent bias samples (no DLPF correlation)
  std::optional<int> mc_runs;  ///< Monte Carlo runs (unset: gyro::max_band_runs(rounds); 0: none)
  std::uint64_t seed = 1;
  int rounds = 5;
  int readings = 4000;
  double reading_interval_s = 0.015;
  std::string json_path;
};

void add_noise_options(CLI::App& app, NoiseOptions& o) {
  app.add_option("--allan-json", o.allan_json, "noise terms from the JSON of 'gyro-report allan --json'")
      ->type_name("FILE");
  app.add_flag("--rig-model", o.rig_model,
               "noise of the virtual rig's sensor model instead of the datasheet");
  app.add_option("--arw", o.arw_deg_rth, "angle random walk, deg/sqrt(h) (overrides)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--bias-instability", o.bi_deg_h, "bias instability, deg/h (overrides)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--rrw", o.rrw_deg_h_rth, "rate random walk, deg/h/sqrt(h) (overrides)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--dlpf-cfg", o.dlpf_cfg, "MPU6050 DLPF_CFG 0..6 (bandwidth 256..5 Hz)")
      ->default_val(2)
      ->check(CLI::Range(0, 6));
  app.add_flag("--no-dlpf", o.no_dlpf,
               "closed form without the DLPF: bias samples independent (variance N^2/dt each)");
  app.add_option("--rounds", o.rounds, "runs per N for the expected maximum")
      ->default_val(5)
      ->check(CLI::Range(1, 100));
  app.add_option("--readings", o.readings, "yaw readings per run")
      ->default_val(4000)
      ->check(CLI::Range(2, 1000000));
  app.add_option("--reading-interval-s", o.reading_interval_s, "spacing of the yaw readings, s")
      ->default_val(0.015)
      ->check(CLI::Range(0.001, 10.0));
  app.add_option("--mc-runs", o.mc_runs,
                 "Monte Carlo runs (default: as many as the 10-90 % band of the maximum over --rounds needs, "
                 "1079 for 5 rounds; 0: no Monte Carlo)")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--seed", o.seed, "Monte Carlo seed (run r uses seed + r)")->default_val(1);
  app.add_option("--json", o.json_path, "write the answer as JSON to FILE, '-' for stdout")
      ->type_name("FILE|-");
}

/// The terms, their Gauss-Markov bias included (what the closed form and the Monte Carlo take).
struct NoiseModel {
  NoiseTerms terms;
  std::string source;  ///< where the terms came from
  /// What terms.gauss_markov is, for the text (when its sd is > 0).
  std::string gm_note;
};

Result<NoiseModel> noise_model(const NoiseOptions& o) {
  NoiseModel m;
  const auto cfg = static_cast<std::uint8_t>(o.dlpf_cfg);
  if (!o.allan_json.empty()) {
    auto t = read_allan_json_terms(o.allan_json);
    if (!t) return std::move(t).error();
    m.terms = *t;
    m.source = "fitted (" + o.allan_json + ")";
    m.gm_note = "fitted to the Allan curve; the closed form is exact for it";
  } else if (o.rig_model) {
    const ClosedFormInputs in = closed_form_inputs(SensorConfig{}, cfg);
    m.terms = in.terms;
    m.source = "the virtual rig's sensor model";
    m.gm_note = "exact in the model";
  } else {
    m.terms = datasheet_noise_terms();
    m.source = "datasheet (white noise only)";
  }
  const bool overridden = o.arw_deg_rth || o.bi_deg_h || o.rrw_deg_h_rth;
  if (o.arw_deg_rth) m.terms.angle_random_walk_dps_rthz = *o.arw_deg_rth / 60.0;
  if (o.bi_deg_h) {
    m.terms.bias_instability_dps = *o.bi_deg_h / 3600.0;
    m.terms.gauss_markov = {};  // the given B replaces the model's Gauss-Markov process
  }
  if (o.rrw_deg_h_rth) m.terms.rate_random_walk_dps_rts = *o.rrw_deg_h_rth / std::pow(3600.0, 1.5);
  if (overridden) m.source += ", with terms given on the command line";
  return m;
}

std::string terms_text(const NoiseModel& m) {
  const NoiseTermsUserUnits u = user_units(m.terms);
  std::string s = fmt::format("noise terms: {}\n", m.source);
  s += fmt::format("  angle random walk N    {:.6g} deg/sqrt(h)  ({:.6g} deg/s/sqrt(Hz))\n",
                   u.angle_random_walk_deg_per_sqrt_h, m.terms.angle_random_walk_dps_rthz);
  const GaussMarkovBias& gm = m.terms.gauss_markov;
  if (gm.sd_dps > 0.0) {
    s += fmt::format("  bias instability       Gauss-Markov, sd {:.6g} deg/s over {:.6g} s ({})\n", gm.sd_dps,
                     gm.tau_s, m.gm_note);
  }
  if (!(gm.sd_dps > 0.0) || m.terms.bias_instability_dps > 0.0) {  // both when a fit gives both
    s += fmt::format("  bias instability B     {:.6g} deg/h  (flicker floor, not a random walk)\n",
                     u.bias_instability_deg_per_h);
  }
  s += fmt::format("  rate random walk K     {:.6g} deg/h/sqrt(h)  ({:.6g} deg/s/sqrt(s))\n",
                   u.rate_random_walk_deg_per_h_per_sqrt_h, m.terms.rate_random_walk_dps_rts);
  return s;
}

nlohmann::ordered_json terms_json(const NoiseModel& m) {
  const NoiseTermsUserUnits u = user_units(m.terms);
  return {{"source", m.source},
          {"angle_random_walk_deg_per_sqrt_h", u.angle_random_walk_deg_per_sqrt_h},
          {"bias_instability_deg_per_h", u.bias_instability_deg_per_h},
          {"rate_random_walk_deg_per_h_per_sqrt_h", u.rate_random_walk_deg_per_h_per_sqrt_h},
          {"angle_random_walk_dps_per_sqrt_hz", m.terms.angle_random_walk_dps_rthz},
          {"bias_instability_dps", m.terms.bias_instability_dps},
          {"rate_random_walk_dps_per_sqrt_s", m.terms.rate_random_walk_dps_rts},
          {"gauss_markov_sd_dps", m.terms.gauss_markov.sd_dps},
          {"gauss_markov_tau_s", m.terms.gauss_markov.tau_s}};
}

DriftProtocol protocol_of(const NoiseOptions& o, int samples, double interval_s) {
  DriftProtocol p;
  p.samples = samples;
  p.sample_interval_s = interval_s;
  p.readings = o.readings;
  p.reading_interval_s = o.reading_interval_s;
  p.rounds = o.rounds;
  p.dlpf_bandwidth_hz = o.no_dlpf ? 0.0 : dlpf_bandwidth_hz(static_cast<std::uint8_t>(o.dlpf_cfg));
  return p;
}

/// What libgyro's predicted table takes from the options, at `interval_s` (the model is all in the terms).
PredictionOptions prediction_options(const NoiseOptions& o, double interval_s) {
  PredictionOptions p;
  p.protocol = protocol_of(o, 1, interval_s);
  p.mc_runs = o.mc_runs;
  p.seed = o.seed;
  return p;
}

/// The band keys of one row, for both JSON writers (after the existing keys).
void add_band_json(const ReportPrediction::Row& r, nlohmann::ordered_json& row) {
  row["closed_form_sd_slope_dps"] = json_or_null(r.closed_form_sd_dps);
  row["mean_band_low_slope_dps"] = json_or_null(r.mean_band_low_dps);
  row["mean_band_high_slope_dps"] = json_or_null(r.mean_band_high_dps);
  row["mean_band_from"] = r.mean_band_from == MeanBandFrom::none
                              ? nlohmann::ordered_json(nullptr)
                              : nlohmann::ordered_json(mean_band_from_name(r.mean_band_from));
  row["max_band_low_slope_dps"] = json_or_null(r.max_band_low_dps);
  row["max_band_high_slope_dps"] = json_or_null(r.max_band_high_dps);
  row["max_band_low_se_slope_dps"] = json_or_null(r.max_band_low_se_dps);
  row["max_band_high_se_slope_dps"] = json_or_null(r.max_band_high_se_dps);
}

/// The JSON array of the maximum band's probabilities.
nlohmann::ordered_json band_probabilities_json() { return {kMaxBandLowProbability, kMaxBandHighProbability}; }

/// The runs and what they give the band's edges, for every output:
/// "monte_carlo_runs", "monte_carlo_runs_from" and
/// "max_band_edge_coverage_sd" (null without a Monte Carlo), added to `doc`.
void add_runs_json(int runs, bool automatic, int rounds, nlohmann::ordered_json& doc) {
  doc["monte_carlo_runs"] = runs;
  doc["monte_carlo_runs_from"] = automatic ? "automatic" : "option";
  doc["max_band_edge_coverage_sd"] =
      runs > 0 ? nlohmann::ordered_json{max_band_edge_coverage_sd(rounds, kMaxBandLowProbability, runs),
                                        max_band_edge_coverage_sd(rounds, kMaxBandHighProbability, runs)}
               : nlohmann::ordered_json(nullptr);
}

int fail(std::string_view cmd, const std::string& m) {
  fmt::print(stderr, "gyro-report {}: error: {}\n", cmd, escape_control(m));
  return exit_code::failed;
}

int usage(std::string_view cmd, const std::string& m) {
  return apps::usage_error(fmt::format("gyro-report {}", cmd), m);
}

Result<std::vector<double>> parse_list(const std::string& text, std::string_view what) {
  std::vector<double> out;
  for (const std::string_view item : apps::split_comma_list(text)) {
    const auto v = parse_log_number(item);
    if (!v || !(*v > 0.0))
      return make_error(Errc::invalid_argument, fmt::format("{}: '{}' is not a positive number", what, item));
    out.push_back(*v);
  }
  return out;
}

/// Emits text or JSON to stdout / a file: JSON replaces stdout text with '-'.
int emit(std::string_view cmd, const NoiseOptions& o, const std::string& text, const std::string& json) {
  std::string out = text;
  if (!o.json_path.empty()) {
    if (o.json_path == "-") {
      out = json;
    } else if (auto w = write_output(o.json_path, json); !w) {
      return fail(cmd, w.error().message);
    }
  }
  if (auto w = write_output("-", out); !w) return fail(cmd, w.error().message);
  return exit_code::ok;
}

/// The options of `gyro-report recommend`, as parsed.
struct RecommendArgs {
  NoiseOptions o;
  std::optional<double> max_wait_s, target_dps;
  std::string intervals = "0.001,0.002,0.005,0.01";
  int max_samples = 100000;
  std::string warmup;  ///< --warmup FILE (empty: none)
  WarmUpOptions warm_up;
  std::optional<double> warmup_bias_tolerance_dps;  ///< --warmup-bias-tolerance-dps (else tolerance_c)
};

/// The warm-up part of recommend: its text lines and its JSON object.
struct WarmUpAnswer {
  std::string text;
  nlohmann::ordered_json json;
};

Result<WarmUpAnswer> warm_up_answer(const std::string& path, WarmUpOptions opt,
                                    std::optional<double> bias_tolerance_dps) {
  auto rec = read_temperature_record(path);
  if (!rec) return std::move(rec).error();
  std::optional<BiasWarmUp> bias;
  if (bias_tolerance_dps) {
    TemperatureFitOptions fit;
    fit.bin_s = opt.bin_s;
    auto b = fit_warm_up_for_bias(*rec, *bias_tolerance_dps, opt, fit);
    if (!b) return std::move(b).error();
    bias = std::move(*b);
    opt.tolerance_c = bias->tolerance_c;
  }
  auto w = bias ? Result<WarmUp>(bias->warm_up) : fit_warm_up(rec->t_s, rec->temp_c, opt);
  if (!w) return make_error(w.error().code, fmt::format("{}: {}", path, w.error().message));
  WarmUpAnswer a;
  a.text = fmt::format(
      "warm-up ({}, {} bins of {:g} s over {:.1f} s): T = {:.3f} {} {:.3f} exp(-t / {:.4g} s) C, "
      "rms {:.3g} C\n",
      path, w->bins, opt.bin_s, w->record_s, w->final_c, w->amplitude_c < 0 ? "-" : "+",
      std::fabs(w->amplitude_c), w->tau_s, w->residual_rms_c);
  if (bias) {
    a.text += fmt::format(
        "tolerance: a bias within {:g} deg/s is {:.3g} C at k = {:.4g} deg/s per deg C ({}, the largest |k| "
        "fitted on the record)\n",
        *bias_tolerance_dps, bias->tolerance_c, bias->coeff_dps_per_c, bias->axis);
  }
  if (w->settled_from_start) {
    a.text += fmt::format(
        "wait after power-on before calibrating: 0 s: the die stayed within {:.3g} C of its last value "
        "over the whole record (settled before it began, or it never moved)\n",
        opt.tolerance_c);
  } else if (!w->settling_seen) {
    a.text += fmt::format(
        "wait after power-on before calibrating: unknown: the temperature moves all through the record "
        "with no bend towards a final value; record longer (several time constants of the warm-up)\n");
  } else {
    a.text += fmt::format(
        "wait after power-on before calibrating: {:.4g} s (from then on the die stays within {:.3g} C of "
        "its final {:.3f} C; counted from the record's first row)\n",
        w->wait_s, opt.tolerance_c, w->final_c);
    if (!w->within_record) {
      a.text += fmt::format(
          "  extrapolated: the record ends at {:.1f} s, before that; record at least {:.0f} s to see it\n",
          w->record_s, std::ceil(w->wait_s));
    }
  }
  if (w->residual_rms_c > opt.tolerance_c) {
    a.text +=
        fmt::format("  the curve fits the record poorly (rms {:.3g} C > the tolerance): the wait is rough\n",
                    w->residual_rms_c);
  }
  a.json = {{"file", path},
            {"rule",
             "tau ln(|A| / tolerance_c) of T = T_final + A exp(-t/tau) fitted to the bins; 0 if settled "
             "from the start; null if no settling is seen"},
            {"bin_s", opt.bin_s},
            {"tolerance_c", opt.tolerance_c},
            {"wait_s", w->wait_s},
            {"within_record", w->within_record},
            {"settling_seen", w->settling_seen},
            {"settled_from_start", w->settled_from_start},
            {"final_temp_c", w->final_c},
            {"amplitude_c", w->amplitude_c},
            {"tau_s", w->tau_s},
            {"residual_rms_c", w->residual_rms_c},
            {"bins", w->bins},
            {"record_s", w->record_s},
            {"bias_tolerance_dps", json_or_null(bias_tolerance_dps)},
            {"bias_axis", bias ? nlohmann::ordered_json(bias->axis) : nlohmann::ordered_json(nullptr)},
            {"bias_coefficient_dps_per_c",
             bias ? nlohmann::ordered_json(bias->coeff_dps_per_c) : nlohmann::ordered_json(nullptr)}};
  return a;
}

int run_recommend(const RecommendArgs& args) {
  const auto& [o, max_wait_s, target_dps, intervals, max_samples, warmup, warm_up, bias_tolerance] = args;
  constexpr std::string_view cmd = "recommend";
  if (!max_wait_s && !target_dps && warmup.empty()) {
    return usage(cmd, "give --max-wait-s, --target-slope-dps, --warmup FILE or several of them");
  }
  std::optional<WarmUpAnswer> warm;
  if (!warmup.empty()) {
    auto w = warm_up_answer(warmup, warm_up, bias_tolerance);
    if (!w) return fail(cmd, w.error().message);
    warm = std::move(*w);
  }
  if (!max_wait_s && !target_dps) {  // the warm-up alone
    nlohmann::ordered_json j;
    j["warm_up"] = warm->json;
    return emit(cmd, o, warm->text, json_text(j));
  }
  auto dts = parse_list(intervals, "--intervals");
  if (!dts) return usage(cmd, dts.error().message);
  auto model = noise_model(o);
  if (!model) return fail(cmd, model.error().message);

  RecommendRequest req;
  req.max_wait_s = max_wait_s;
  req.target_slope_dps = target_dps;
  req.sample_intervals_s = *dts;
  req.max_samples = max_samples;
  req.protocol = protocol_of(o, 1, dts->front());
  auto rec = recommend_protocol(model->terms, req);
  if (!rec) return fail(cmd, rec.error().message);
  const DriftProtocol chosen = protocol_of(o, rec->samples, rec->sample_interval_s);
  std::optional<SlopeMonteCarlo> mc;
  if (const int runs = prediction_runs(o.mc_runs, chosen.rounds); runs > 0) {
    auto m = monte_carlo_slopes(model->terms, chosen, runs, o.seed);
    if (!m) return fail(cmd, m.error().message);
    mc = std::move(*m);
  }

  // The same wait at every candidate interval: where more samples stop helping.
  const double bandwidth_hz = chosen.dlpf_bandwidth_hz;
  const double knee_s = bandwidth_hz > 0.0 ? 1.0 / (4.0 * bandwidth_hz) : 0.0;
  const double wait_for_table = max_wait_s.value_or(rec->wait_s);
  struct Row {
    double dt;
    int n;
    double slope;
  };
  std::vector<Row> rows;
  for (double dt : *dts) {
    const int n = static_cast<int>(std::floor(wait_for_table / dt + 1e-9));
    if (n < 1) continue;
    auto s = predict_slope_closed_form(model->terms, protocol_of(o, n, dt), false);
    if (!s) return fail(cmd, s.error().message);
    rows.push_back({dt, n, s->mean_dps});
  }

  std::string t = terms_text(*model);
  t += fmt::format("\nask: {}{}{}\n", max_wait_s ? fmt::format("wait at most {:.4g} s", *max_wait_s) : "",
                   max_wait_s && target_dps ? ", " : "",
                   target_dps ? fmt::format("reach a slope of {:.4g} deg/s", *target_dps) : "");
  t += fmt::format("recommended: N = {} samples, {:.4g} ms apart: a still wait of {:.4g} s\n", rec->samples,
                   rec->sample_interval_s * 1e3, rec->wait_s);
  t += fmt::format("expected drift slope: {:.4g} deg/s mean (closed form{})\n", rec->expected_slope_dps,
                   rec->approximate ? ", approximate: bias instability as a random constant" : "");
  if (mc) {
    const MaxBand& b = mc->max_band;
    t += fmt::format(
        "  Monte Carlo ({} runs{}): mean {:.4g} deg/s, expected maximum over {} rounds {:.4g} deg/s\n"
        "  the maximum over {} rounds falls in {:.4g}..{:.4g} deg/s with 80 % probability (its 10 % and 90 % "
        "quantiles; edges +- {:.2g} / {:.2g} deg/s, their coverage +- {:.3f} / {:.3f}, 1 sd)\n",
        b.runs, o.mc_runs ? ", --mc-runs" : ", enough for that band", mc->distribution.mean_dps, o.rounds,
        mc->distribution.expected_max_dps, o.rounds, b.low_dps, b.high_dps, b.low_se_dps, b.high_se_dps,
        b.low_coverage_sd, b.high_coverage_sd);
  }
  if (target_dps) {
    t += rec->target_reached ? fmt::format("target {:.4g} deg/s: reached\n", *target_dps)
                             : fmt::format("target {:.4g} deg/s: NOT reached; this is the best possible{}\n",
                                           *target_dps, max_wait_s ? " within the wait" : "");
  }
  if (std::isfinite(rec->best_wait_s)) {
    t += fmt::format("waiting longer stops helping past T* = sqrt(3) N/K = {:.4g} s (rate random walk)\n",
                     rec->best_wait_s);
  } else {
    t += "no rate random walk in the terms: T* is unlimited (a longer wait always helps, ever more slowly)\n";
  }
  t += fmt::format(
      "floor: {:.4g} deg/s, the best slope at any wait (at T*, or 1000 s without rate random walk)\n",
      rec->floor_slope_dps);
  t += o.no_dlpf ? fmt::format("\nshorter sample interval? same wait of {:.4g} s, no DLPF in the model:\n",
                               wait_for_table)
                 : fmt::format("\nshorter sample interval? same wait of {:.4g} s, DLPF_CFG {} ({:.0f} Hz):\n",
                               wait_for_table, o.dlpf_cfg, bandwidth_hz);
  t += fmt::format("  {:>12} {:>8} {:>14}\n", "interval_ms", "N", "slope_dps");
  for (const Row& r : rows) t += fmt::format("  {:>12.4g} {:>8} {:>14.4g}\n", r.dt * 1e3, r.n, r.slope);
  if (o.no_dlpf) {
    t += "  without the DLPF every sample is independent, so a shorter interval always helps (add the DLPF "
         "with --dlpf-cfg to see where it stops)\n";
  } else {
    t += fmt::format(
        "  below about {:.3g} ms (1/(4B), B = {:.0f} Hz) the DLPF makes samples correlated: more samples in "
        "the same "
        "wait stop helping; only a longer wait does\n",
        knee_s * 1e3, bandwidth_hz);
  }

  using nlohmann::ordered_json;
  ordered_json j;
  j["noise_terms"] = terms_json(*model);
  j["max_wait_s"] = json_or_null(max_wait_s);
  j["target_slope_dps"] = json_or_null(target_dps);
  j["recommendation"] = {{"samples", rec->samples},
                         {"sample_interval_s", rec->sample_interval_s},
                         {"wait_s", rec->wait_s},
                         {"expected_slope_dps", rec->expected_slope_dps},
                         {"target_reached", rec->target_reached},
                         {"best_wait_s", rec->best_wait_s},
                         {"floor_slope_dps", rec->floor_slope_dps},
                         {"approximate", rec->approximate}};
  if (mc) {
    const auto& band = mc->max_band;
    j["monte_carlo"] = {{"runs", band.runs},
                        {"runs_from", o.mc_runs ? "option" : "automatic"},
                        {"seed", o.seed},
                        {"mean_slope_dps", mc->distribution.mean_dps},
                        {"sd_slope_dps", mc->distribution.sd_dps},
                        {"rounds", o.rounds},
                        {"expected_max_slope_dps", mc->distribution.expected_max_dps},
                        {"max_band_probabilities", band_probabilities_json()},
                        {"max_band_low_slope_dps", band.low_dps},
                        {"max_band_high_slope_dps", band.high_dps},
                        {"max_band_low_se_slope_dps", band.low_se_dps},
                        {"max_band_high_se_slope_dps", band.high_se_dps},
                        {"max_band_edge_coverage_sd", {band.low_coverage_sd, band.high_coverage_sd}}};
  } else {
    j["monte_carlo"] = nullptr;
  }
  j["dlpf"] = {{"dlpf_cfg", o.no_dlpf ? ordered_json(nullptr) : ordered_json(o.dlpf_cfg)},
               {"bandwidth_hz", bandwidth_hz},
               {"correlated_below_interval_s", o.no_dlpf ? ordered_json(nullptr) : ordered_json(knee_s)}};
  ordered_json same_wait_rows = ordered_json::array();
  for (const Row& r : rows) {
    same_wait_rows.push_back(
        {{"sample_interval_s", r.dt}, {"samples", r.n}, {"expected_slope_dps", r.slope}});
  }
  j["same_wait"] = {{"wait_s", wait_for_table}, {"intervals", std::move(same_wait_rows)}};
  if (warm) {
    t += "\n" + warm->text;
    j["warm_up"] = warm->json;
  }
  return emit(cmd, o, t, json_text(j));
}

/// The options of `gyro-report predict`, as parsed.
struct PredictArgs {
  NoiseOptions o;
  std::string samples_text = "10,50,100,500,1000";
  double interval_s = 0.005;
};

int run_predict(const PredictArgs& args) {
  const auto& [o, samples_text, interval_s] = args;
  constexpr std::string_view cmd = "predict";
  auto ns = parse_list(samples_text, "--samples");
  if (!ns) return usage(cmd, ns.error().message);
  for (double n : *ns) {
    if (n != std::floor(n) || n > 1e7) return usage(cmd, fmt::format("--samples: {} is not a whole N", n));
  }
  auto model = noise_model(o);
  if (!model) return fail(cmd, model.error().message);
  std::vector<int> samples;
  for (double n : *ns) samples.push_back(static_cast<int>(n));
  auto table = predict_table(model->terms, samples, prediction_options(o, interval_s));
  if (!table) return fail(cmd, table.error().message);

  std::string t = terms_text(*model);
  t += fmt::format(
      "\nprotocol: bias from N samples {:.4g} ms apart, {} readings {:.4g} ms apart, DLPF_CFG {}\n",
      interval_s * 1e3, o.readings, o.reading_interval_s * 1e3, o.dlpf_cfg);
  t += fmt::format("{:>8} {:>14} {:>14} {:>14} {:>14} {:>14}\n", "N", "closed_mean", "mc_mean",
                   fmt::format("mc_max_of_{}", o.rounds), "paper_average", "paper_max");
  nlohmann::ordered_json j;
  j["noise_terms"] = terms_json(*model);
  j["sample_interval_s"] = interval_s;
  j["rounds"] = o.rounds;
  j["max_band_probabilities"] = band_probabilities_json();
  add_runs_json(table->mc_runs, table->mc_runs_automatic, o.rounds, j);
  nlohmann::ordered_json predictions = nlohmann::ordered_json::array();
  auto cell = [](std::optional<double> v) { return v ? fmt::format("{:.4f}", *v) : std::string("-"); };
  for (const PredictedSlopes& r : table->rows) {
    t += fmt::format("{:>8} {:>14} {:>14} {:>14} {:>14} {:>14}\n", r.samples, cell(r.closed_form_mean_dps),
                     cell(r.mc_mean_dps), cell(r.mc_expected_max_dps), cell(r.paper_average_dps),
                     cell(r.paper_max_dps));
    nlohmann::ordered_json row = {{"samples", r.samples},
                                  {"closed_form_mean_slope_dps", r.closed_form_mean_dps},
                                  {"monte_carlo_mean_slope_dps", json_or_null(r.mc_mean_dps)},
                                  {"monte_carlo_expected_max_slope_dps", json_or_null(r.mc_expected_max_dps)},
                                  {"paper_average_slope_dps", json_or_null(r.paper_average_dps)},
                                  {"paper_max_slope_dps", json_or_null(r.paper_max_dps)}};
    add_band_json(r, row);
    predictions.push_back(std::move(row));
  }
  j["predictions"] = std::move(predictions);
  j["closed_form_approximate"] = table->approximate;
  t += "slopes in deg/s; the paper's values are its Tables 3-7 (5 rounds each, at 5 ms)\n";
  if (table->mc_runs > 0) {
    t += fmt::format(
        "Monte Carlo: {} runs of the closed form's model{} (seed {}); the 10-90 % band of the maximum over "
        "{} "
        "(--json) then holds it with 80 % +- {:.3f} / {:.3f} at its edges (1 sd)\n",
        table->mc_runs, o.mc_runs ? " (--mc-runs)" : ", enough for that band", o.seed, o.rounds,
        table->max_band_low_coverage_sd, table->max_band_high_coverage_sd);
  }
  if (table->approximate) t += "closed form approximate: bias instability taken as a random constant\n";
  return emit(cmd, o, t, json_text(j));
}

}  // namespace

apps::Subcommand add_recommend_command(CLI::App& parent) {
  CLI::App& app = subcommand(parent, "recommend", std::string(kRecommendHelp) + "\n" + kNoiseHelp, 32);
  auto a = std::make_shared<RecommendArgs>();
  auto& [o, max_wait_s, target_dps, intervals, max_samples, warmup, warm_up, bias_tolerance] = *a;
  app.add_option("--max-wait-s", max_wait_s, "longest still wait for the bias, s")
      ->check(CLI::PositiveNumber);
  app.add_option("--target-slope-dps", target_dps, "drift slope to reach, deg/s")->check(CLI::PositiveNumber);
  app.add_option("--intervals", intervals, "candidate sample intervals, s, comma-separated")
      ->default_val("0.001,0.002,0.005,0.01");
  app.add_option("--max-samples", max_samples, "largest N considered")
      ->default_val(100000)
      ->check(CLI::Range(1, 10000000));
  auto* warmup_opt =
      app.add_option("--warmup", warmup,
                     "IMU stream (with temp_c) from power-on: how long to wait before calibrating")
          ->type_name("FILE");
  auto* tol_c =
      app.add_option("--warmup-tolerance-c", warm_up.tolerance_c,
                     "--warmup: settled once the die stays within this of its final temperature, deg C")
          ->default_val(0.5)
          ->check(CLI::PositiveNumber)
          ->needs(warmup_opt);
  app.add_option(
         "--warmup-bias-tolerance-dps", bias_tolerance,
         "--warmup: settled once the bias stays within this, deg/s (the temperature tolerance is this "
         "over the record's largest fitted |k|)")
      ->check(CLI::PositiveNumber)
      ->excludes(tol_c)
      ->needs(warmup_opt);
  app.add_option("--warmup-bin-s", warm_up.bin_s, "--warmup: bin length of the temperature, s")
      ->default_val(1.0)
      ->check(CLI::PositiveNumber)
      ->needs(warmup_opt);
  add_noise_options(app, o);
  return {&app, [a] { return run_recommend(*a); }};
}

apps::Subcommand add_predict_command(CLI::App& parent) {
  CLI::App& app = subcommand(parent, "predict", std::string(kPredictHelp) + "\n" + kNoiseHelp, 32);
  auto a = std::make_shared<PredictArgs>();
  auto& [o, samples_text, interval_s] = *a;
  app.add_option("--samples", samples_text, "the N to predict, comma-separated")
      ->default_val("10,50,100,500,1000");
  app.add_option("--interval-s", interval_s, "sample interval of the bias readings, s")
      ->default_val(0.005)
      ->check(CLI::Range(0.001, 1.0));
  add_noise_options(app, o);
  return {&app, [a] { return run_predict(*a); }};
}

Result<ReportPrediction> predict_for_report(const ReportPredictionOptions& options,
                                            const std::vector<int>& samples) {
  if (options.rounds < 1 || options.mc_runs.value_or(0) < 0 || !(options.sample_interval_s > 0.0) ||
      options.readings < 2 || !(options.reading_interval_s > 0.0)) {
    return make_error(Errc::invalid_argument,
                      "prediction: rounds >= 1, runs >= 0, readings >= 2 and positive intervals needed");
  }
  NoiseOptions o;  // predict's defaults (readings, reading interval, DLPF) but for these
  o.allan_json = options.allan_json;
  o.rig_model = options.rig_model;
  o.rounds = options.rounds;
  o.mc_runs = options.mc_runs;
  o.seed = options.seed;
  o.readings = options.readings;
  o.reading_interval_s = options.reading_interval_s;
  auto model = noise_model(o);
  if (!model) return std::move(model).error();
  const bool fitted_here = o.allan_json.empty() && !o.rig_model && options.fitted_terms;
  if (fitted_here) {  // what --allan-json of the same fit reads
    model->terms = *options.fitted_terms;
    model->source = "fitted (" + options.fitted_from + ")";
  }
  auto table = predict_table(model->terms, samples, prediction_options(o, options.sample_interval_s));
  if (!table) return std::move(table).error();
  ReportPrediction out;
  out.model = !o.allan_json.empty() || fitted_here ? "Allan fit" : o.rig_model ? "rig model" : "datasheet";
  out.source = model->source;
  out.rounds = table->rounds;
  out.mc_runs = table->mc_runs;
  out.mc_runs_automatic = table->mc_runs_automatic;
  out.max_band_low_coverage_sd = table->max_band_low_coverage_sd;
  out.max_band_high_coverage_sd = table->max_band_high_coverage_sd;
  out.seed = o.seed;
  out.sample_interval_s = options.sample_interval_s;
  out.readings = o.readings;
  out.reading_interval_s = o.reading_interval_s;
  out.reading_interval_from_logs = options.reading_interval_from_logs;
  out.reading_interval_note = options.reading_interval_note;
  out.max_band_low_probability = kMaxBandLowProbability;
  out.max_band_high_probability = kMaxBandHighProbability;
  out.approximate = table->approximate;
  out.rows = std::move(table->rows);
  return out;
}

nlohmann::ordered_json prediction_json(const ReportPrediction& p) {
  nlohmann::ordered_json j;
  j["model"] = p.model;
  j["source"] = p.source;
  j["rounds"] = p.rounds;
  add_runs_json(p.mc_runs, p.mc_runs_automatic, p.rounds, j);
  j["seed"] = p.seed;
  j["sample_interval_s"] = p.sample_interval_s;
  j["readings"] = p.readings;
  j["reading_interval_s"] = p.reading_interval_s;
  j["reading_interval_from"] = p.reading_interval_from_logs ? "logs" : "paper_default";
  j["reading_interval_note"] = p.reading_interval_from_logs ? nlohmann::ordered_json(nullptr)
                                                            : nlohmann::ordered_json(p.reading_interval_note);
  j["closed_form_approximate"] = p.approximate;
  j["max_band_probabilities"] = {p.max_band_low_probability, p.max_band_high_probability};
  nlohmann::ordered_json slopes = nlohmann::ordered_json::array();
  for (const ReportPrediction::Row& r : p.rows) {
    nlohmann::ordered_json row = {
        {"samples", r.samples},
        {"closed_form_mean_slope_dps", r.closed_form_mean_dps},
        {"monte_carlo_mean_slope_dps", json_or_null(r.mc_mean_dps)},
        {"monte_carlo_expected_max_slope_dps", json_or_null(r.mc_expected_max_dps)}};
    add_band_json(r, row);
    slopes.push_back(std::move(row));
  }
  j["slopes"] = std::move(slopes);
  return j;
}

}  // namespace gyro::report
