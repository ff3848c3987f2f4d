// gyro-report temp (see temp_command.h): reads each IMU stream
// (gyro/temperature_record.h), fits each gyro axis (gyro/temperature_fit.h),
// prints a table per file or the JSON.
#include "temp_command.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_subcommand.h"
#include "gyro/temperature_fit.h"
#include "gyro/temperature_record.h"
#include "gyro/text_escape.h"
#include "gyro_apps/command_line.h"
#include "json_output.h"
#include "report.h"

namespace gyro::report {
namespace {

constexpr const char* kTempHelp = R"(gyro-report temp: each gyro axis's rate against the die temperature.

FILE is an IMU stream with a temp_c column ('gyro-capture stream --channels
gx,gy,gz,temp', docs/formats.md), best one started at power-on, while the
die warms up (or cools) by several degrees. Each file is fitted on its own.

The record is cut into bins of --bin-s seconds from its first row; each bin
gives the mean rate and the mean temperature of its rows (lost slots, nan,
skipped; a bin with fewer rows than half the fullest is dropped). Then per
axis the least-squares line rate = a + k * T over the bins: printed are k in
deg/s per deg C with its standard error, R^2, the bins' temperature range
and the number of bins. When the bins span less than --min-range-c the
axis is not resolved: no k is printed (a warning says why) instead of a
plausible wrong number. The standard error allows for bins that a bias
instability or random walk correlates: the independent bins' se times
sqrt(F), F from the residuals' and the temperatures' autocorrelations
(docs/temperature.md).

--json writes {"bin_s", "min_range_c", "files": [{"file", "rows",
"lost_rows", "duration_s", "axes": [{"axis", "resolved",
"coefficient_dps_per_c", "coefficient_se_dps_per_c", "se_inflation",
"intercept_dps", "r2", "temp_min_c", "temp_max_c", "temp_range_c", "bins", "bins_dropped",
"rows", "warning"}]}]} (null where not resolved).

Exit status: 0 success (unresolved axes included), 1 bad input (message on
stderr), 2 usage error.)";

struct TempArgs {
  std::vector<std::string> files;
  TemperatureFitOptions fit;
  std::string json_path;
};

int fail(const std::string& m) {
  fmt::print(stderr, "gyro-report temp: error: {}\n", escape_control(m));
  return exit_code::failed;
}

std::string cell(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : std::string("-");
}

int run_temp(const TempArgs& a) {
  using nlohmann::ordered_json;
  std::string text;
  ordered_json files = ordered_json::array();
  for (const std::string& path : a.files) {
    auto rec = read_temperature_record(path);
    if (!rec) return fail(rec.error().message);
    if (rec->axes.empty()) {
      return fail(fmt::format(
          "{}: no gyro column (gx_dps, gy_dps, gz_dps): nothing to fit against temp_c; record with "
          "'gyro-capture stream --channels gx,gy,gz,temp'",
          path));
    }
    const double duration_s = rec->t_s.empty() ? 0.0 : rec->t_s.back() - rec->t_s.front();
    text += fmt::format("{}: {} rows ({} lost), {:.1f} s, bins of {:g} s\n", path, rec->t_s.size(),
                        rec->lost_rows, duration_s, a.fit.bin_s);
    text += fmt::format("  {:<8} {:>14} {:>14} {:>8} {:>11} {:>11} {:>9} {:>6}\n", "axis", "k_dps_per_c",
                        "se_dps_per_c", "r2", "temp_min_c", "temp_max_c", "range_c", "bins");
    ordered_json axes = ordered_json::array();
    std::vector<std::string> warnings;
    for (std::size_t k = 0; k < rec->axes.size(); ++k) {
      const std::string& axis = rec->axes[k];
      auto f = fit_temperature_coefficient(rec->t_s, rec->temp_c, rec->rate_dps[k], a.fit);
      if (!f) return fail(fmt::format("{}: {}: {}", path, axis, f.error().message));
      std::string warning;
      if (!f->resolved) {
        warning = fmt::format(
            "{}: {}: not resolved: the die covered {:.3g} C over {} bins (less than --min-range-c {:g} C), "
            "too little to say anything about the coefficient; record from power-on while the die warms "
            "up, or across a temperature change",
            path, axis, f->range_c(), f->bins, a.fit.min_range_c);
        warnings.push_back(warning);
      }
      text += fmt::format("  {:<8} {:>14} {:>14} {:>8} {:>11.3f} {:>11.3f} {:>9.3f} {:>6}\n", axis,
                          cell(f->coeff_dps_per_c, 6), cell(f->coeff_se_dps_per_c, 6), cell(f->r2, 4),
                          f->temp_min_c, f->temp_max_c, f->range_c(), f->bins);
      axes.push_back({{"axis", axis},
                      {"resolved", f->resolved},
                      {"coefficient_dps_per_c", f->coeff_dps_per_c},
                      {"coefficient_se_dps_per_c", f->coeff_se_dps_per_c},
                      {"se_inflation", f->se_inflation},
                      {"intercept_dps", f->intercept_dps},
                      {"r2", f->r2},
                      {"temp_min_c", f->temp_min_c},
                      {"temp_max_c", f->temp_max_c},
                      {"temp_range_c", f->range_c()},
                      {"bins", f->bins},
                      {"bins_dropped", f->bins_dropped},
                      {"rows", f->rows},
                      {"warning", warning.empty() ? ordered_json(nullptr) : ordered_json(warning)}});
    }
    for (const std::string& w : warnings) {
      text += "  warning: " + w + "\n";
      fmt::print(stderr, "gyro-report temp: warning: {}\n", escape_control(w));
    }
    files.push_back({{"file", path},
                     {"rows", rec->t_s.size()},
                     {"lost_rows", rec->lost_rows},
                     {"duration_s", duration_s},
                     {"axes", std::move(axes)}});
  }
  text += "k: deg/s per deg C (rate = a + k T, least squares over the bins); se allows for correlated bins\n";
  ordered_json doc;
  doc["bin_s"] = a.fit.bin_s;
  doc["min_range_c"] = a.fit.min_range_c;
  doc["files"] = std::move(files);
  std::string out = text;
  if (!a.json_path.empty()) {
    if (a.json_path == "-") {
      out = json_text(doc);
    } else if (auto w = write_output(a.json_path, json_text(doc)); !w) {
      return fail(w.error().message);
    }
  }
  if (auto w = write_output("-", out); !w) return fail(w.error().message);
  return exit_code::ok;
}

}  // namespace

apps::Subcommand add_temp_command(CLI::App& parent) {
  CLI::App& app = subcommand(parent, "temp", kTempHelp, 30);
  auto a = std::make_shared<TempArgs>();
  app.add_option("FILE", a->files, "IMU streams with a temp_c column (gyro-capture stream --channels ...)")
      ->required();
  app.add_option("--bin-s", a->fit.bin_s, "bin length, s: mean rate and temperature per bin")
      ->default_val(10.0)
      ->check(CLI::PositiveNumber);
  app.add_option("--min-range-c", a->fit.min_range_c,
                 "the bins must span at least this temperature range, deg C, for a coefficient")
      ->default_val(1.0)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--json", a->json_path, "write the fits as JSON to FILE, '-' for stdout")
      ->type_name("FILE|-");
  return {&app, [a] { return run_temp(*a); }};
}

}  // namespace gyro::report
