// gyro-report's outputs: text tables, JSON, CSV, Markdown.
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>

#include "escape.h"
#include "gyro/aggregate.h"
#include "gyro/text_escape.h"
#include "json_output.h"
#include "report.h"

namespace gyro::report {
namespace {

/// A table cell with fixed decimals.
std::string fixed(double v, int decimals) { return fmt::format("{:.{}f}", v, decimals); }

/// Shortest round-trip form of a double (fmt's "{}").
std::string full(double v) { return fmt::format("{}", v); }

nlohmann::ordered_json coefficients_json(const Coefficients& c) {
  return {{"intercept", c.intercept_deg}, {"slope", c.slope_dps}, {"r2", c.r2}};
}

/// A fixed-width text table: the first column left-aligned, the rest right.
std::string text_table(const std::vector<std::string>& head, const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(head.size());
  for (std::size_t i = 0; i < head.size(); ++i) width[i] = head[i].size();
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size() && i < width.size(); ++i) width[i] = std::max(width[i], r[i].size());
  }
  std::string out;
  auto line = [&](const std::vector<std::string>& cells) {
    std::string l;
    for (std::size_t i = 0; i < width.size(); ++i) {
      const std::string& cell = i < cells.size() ? cells[i] : std::string();
      if (i > 0) l += "  ";
      l += i == 0 ? fmt::format("{:<{}}", cell, width[i]) : fmt::format("{:>{}}", cell, width[i]);
    }
    while (!l.empty() && l.back() == ' ') l.pop_back();
    out += l + "\n";
  };
  line(head);
  std::size_t total = 0;
  for (auto w : width) total += w;
  out += std::string(total + 2 * (width.size() - 1), '-') + "\n";
  for (const auto& r : rows) line(r);
  return out;
}

std::string markdown_table(const std::vector<std::string>& head, const std::vector<std::vector<std::string>>& rows) {
  std::string out = "|";
  for (const auto& h : head) out += " " + h + " |";
  out += "\n|";
  // Numbers right-aligned; the first column and a Source column left-aligned.
  for (std::size_t i = 0; i < head.size(); ++i) out += (i == 0 || head[i] == "Source") ? ":---|" : "---:|";
  out += "\n";
  for (const auto& r : rows) {
    out += "|";
    for (std::size_t i = 0; i < head.size(); ++i) out += " " + (i < r.size() ? r[i] : std::string()) + " |";
    out += "\n";
  }
  return out;
}

/// True when the tables carry the stillness columns.
bool shows_stillness(const OutputOptions& opt) {
  return opt.stillness != nullptr && opt.stillness->any_stillness;
}

/// The stillness columns' heads, appended after the others.
void add_stillness_head(std::vector<std::string>& head, const OutputOptions& opt, std::string_view sd_head) {
  if (!shows_stillness(opt)) return;
  head.emplace_back(sd_head);
  head.emplace_back("Calibration");
}

/// The sentences on the flagged runs of condition `samples` (none: empty).
std::vector<std::string> stillness_notes(const OutputOptions& opt, int samples) {
  std::vector<std::string> out;
  if (!shows_stillness(opt)) return out;
  for (const StillnessVerdict* v : opt.stillness->flagged()) {
    if (v->samples == samples) out.push_back(stillness_sentence(*v) + ".");
  }
  return out;
}

/// The rows of one condition's table: a row a round, then Average and
/// Standard error. `source_cell` writes a run's source (a file name: input,
/// escaped for the output it goes to).
std::vector<std::vector<std::string>> condition_rows(const Condition& c, const OutputOptions& opt, bool sources,
                                                     const std::string& absent,
                                                     std::string (*source_cell)(std::string_view)) {
  std::vector<std::vector<std::string>> rows;
  for (const RunFit& r : c.runs) {
    std::vector<std::string> row{std::to_string(r.round), fixed(r.intercept_deg, opt.decimals),
                                 fixed(r.slope_dps, opt.decimals), fixed(r.r2, opt.decimals)};
    if (sources) {
      row.push_back(r.points ? std::to_string(*r.points) : absent);
      row.push_back(source_cell(r.source));
    }
    if (shows_stillness(opt)) {
      const StillnessVerdict* v = opt.stillness->find(c.samples, r.round);
      row.push_back(v && v->sd_dps ? fixed(*v->sd_dps, opt.decimals) : absent);
      row.push_back(v && v->flagged ? fmt::format("MOVED? {:.1f} x", v->ratio.value_or(0.0)) : std::string());
    }
    rows.push_back(std::move(row));
  }
  rows.push_back({"Average", fixed(c.average.intercept_deg, opt.decimals), fixed(c.average.slope_dps, opt.decimals),
                  fixed(c.average.r2, opt.decimals)});
  if (c.standard_error) {
    rows.push_back({"Standard error", fixed(c.standard_error->intercept_deg, opt.decimals),
                    fixed(c.standard_error->slope_dps, opt.decimals), fixed(c.standard_error->r2, opt.decimals)});
  } else {
    rows.push_back({"Standard error", absent, absent, absent});
  }
  return rows;
}

std::vector<std::vector<std::string>> summary_rows(const Campaign& c, const OutputOptions& opt,
                                                   const std::string& absent) {
  std::vector<std::vector<std::string>> rows;
  for (const Condition& cond : c.conditions) {
    rows.push_back({std::to_string(cond.samples), std::to_string(cond.runs.size()),
                    fixed(cond.average.slope_dps, opt.decimals),
                    cond.standard_error ? fixed(cond.standard_error->slope_dps, opt.decimals) : absent,
                    fixed(cond.max_slope_dps, opt.decimals)});
  }
  return rows;
}

std::string reduction_sentence(const Reduction& r, std::string_view arrow) {
  return fmt::format("Reduction from N={} {} N={}: average slope {:.2f} %, maximum slope {:.2f} %", r.from_samples,
                     arrow, r.to_samples, r.average_slope_percent, r.max_slope_percent);
}

}  // namespace

std::string rounding_note(const Campaign& c, int decimals) {
  if (!c.reduction) return {};
  const double scale = std::pow(10.0, decimals);
  const double from = std::round(c.conditions.front().average.slope_dps * scale) / scale;
  const double to = std::round(c.conditions.back().average.slope_dps * scale) / scale;
  const auto rounded = reduction_percent(from, to);
  if (!rounded) return {};
  const std::string exact_text = fmt::format("{:.2f}", c.reduction->average_slope_percent);
  const std::string rounded_text = fmt::format("{:.2f}", *rounded);
  if (exact_text == rounded_text) return {};
  return fmt::format(
      "Note: from the averages rounded to {} decimals ({:.{}f} and {:.{}f} deg/s) the average-slope reduction is "
      "{} % (what a table of rounded averages, like the paper's, gives); from the unrounded averages it is {} %.",
      decimals, from, decimals, to, decimals, rounded_text, exact_text);
}

std::string format_text(const Campaign& c, const OutputOptions& opt) {
  std::string out;
  std::vector<std::string> head{"Round", "Intercept (deg)", "Slope (deg/s)", "R^2"};
  if (opt.with_sources) {
    head.emplace_back("Points");
    head.emplace_back("Source");
  }
  add_stillness_head(head, opt, "Stillness sd (deg/s)");
  for (const Condition& cond : c.conditions) {
    out += fmt::format("Drift error fit, N = {} ({} run{})\n", cond.samples, cond.runs.size(),
                       cond.runs.size() == 1 ? "" : "s");
    out += text_table(head, condition_rows(cond, opt, opt.with_sources, "-", escape_control));
    for (const std::string& n : stillness_notes(opt, cond.samples)) out += "Flag: " + n + "\n";
    out += "\n";
  }
  out += "Summary over N\n";
  out += text_table({"N", "Runs", "Average slope (deg/s)", "Standard error", "Maximum slope (deg/s)"},
                    summary_rows(c, opt, "-"));
  if (c.reduction) {
    out += "\n" + reduction_sentence(*c.reduction, "->") + "\n";
    const std::string note = rounding_note(c, opt.decimals);
    if (!note.empty()) out += note + "\n";
  }
  if (shows_stillness(opt)) out += "\n" + stillness_rule_text() + "\n";
  return out;
}

std::string format_markdown(const Campaign& c, const OutputOptions& opt) {
  std::string out = "# Drift error report\n\n";
  std::vector<std::string> head{"Round", "Intercept (deg)", "Slope (deg/s)", "R²"};
  if (opt.with_sources) {
    head.emplace_back("Points");
    head.emplace_back("Source");
  }
  add_stillness_head(head, opt, "Stillness sd (deg/s)");
  for (const Condition& cond : c.conditions) {
    out += fmt::format("## N = {}\n\n", cond.samples);
    auto rows = condition_rows(cond, opt, opt.with_sources, "–", markdown_code_cell);
    for (auto& row : rows) {
      if (row[0] == "Average" || row[0] == "Standard error") row[0] = "**" + row[0] + "**";
    }
    out += markdown_table(head, rows) + "\n";
    for (const std::string& n : stillness_notes(opt, cond.samples)) out += "**Flag:** " + n + "\n\n";
  }
  out += "## Summary over N\n\n";
  out += markdown_table({"N", "Runs", "Average slope (deg/s)", "Standard error", "Maximum slope (deg/s)"},
                        summary_rows(c, opt, "–"));
  if (c.reduction) {
    out += "\n" + reduction_sentence(*c.reduction, "→") + ".\n";
    const std::string note = rounding_note(c, opt.decimals);
    if (!note.empty()) out += "\n" + note + "\n";
  }
  if (shows_stillness(opt)) out += "\n" + stillness_rule_text() + "\n";
  return out;
}

nlohmann::ordered_json campaign_json(const Campaign& c, const OutputOptions& opt) {
  using nlohmann::ordered_json;
  ordered_json conditions = ordered_json::array();
  for (const Condition& cond : c.conditions) {
    ordered_json runs = ordered_json::array();
    for (const RunFit& r : cond.runs) {
      ordered_json run;
      run["round"] = r.round;
      if (opt.with_sources && r.points) run["points"] = *r.points;
      run["intercept"] = r.intercept_deg;
      run["slope"] = r.slope_dps;
      run["r2"] = r.r2;
      if (opt.with_sources) run["source"] = r.source;
      if (shows_stillness(opt)) {
        const StillnessVerdict* v = opt.stillness->find(cond.samples, r.round);
        run["stillness_sd_dps"] = json_or_null(v ? v->sd_dps : std::nullopt);
        run["stillness_ratio"] = json_or_null(v ? v->ratio : std::nullopt);
        run["moving_calibration"] = v && v->flagged;
      }
      runs.push_back(std::move(run));
    }
    ordered_json condition;
    condition["samples"] = cond.samples;
    condition["runs"] = std::move(runs);
    condition["average"] = coefficients_json(cond.average);
    condition["standard_error"] =
        cond.standard_error ? coefficients_json(*cond.standard_error) : ordered_json(nullptr);
    condition["max_slope"] = cond.max_slope_dps;
    conditions.push_back(std::move(condition));
  }
  ordered_json doc;
  doc["conditions"] = std::move(conditions);
  if (c.reduction) {
    const Reduction& r = *c.reduction;
    doc["reduction"] = {{"from_samples", r.from_samples},
                        {"to_samples", r.to_samples},
                        {"average_slope_percent", r.average_slope_percent},
                        {"max_slope_percent", r.max_slope_percent}};
  }
  if (shows_stillness(opt)) {
    ordered_json flagged = ordered_json::array();
    for (const StillnessVerdict* v : opt.stillness->flagged()) {
      flagged.push_back({{"samples", v->samples}, {"round", v->round}});
    }
    doc["stillness"] = {{"ratio_threshold", kStillnessRatio},
                        {"min_samples", kStillnessMinSamples},
                        {"rule", stillness_rule_text()},
                        {"flagged", std::move(flagged)}};
  }
  return doc;
}

std::string format_json(const Campaign& c, const OutputOptions& opt) {
  return json_text(campaign_json(c, opt));
}

std::string format_csv(const Campaign& c, const OutputOptions& opt) {
  std::string out = "samples,statistic,round,intercept_deg,slope_deg_per_s,r2,points,source,to_samples,percent\n";
  for (const Condition& cond : c.conditions) {
    for (const RunFit& r : cond.runs) {
      out += fmt::format("{},run,{},{},{},{},{},{},,\n", cond.samples, r.round, full(r.intercept_deg),
                         full(r.slope_dps), full(r.r2),
                         opt.with_sources && r.points ? std::to_string(*r.points) : std::string(),
                         opt.with_sources ? csv_text_cell(r.source) : std::string());
    }
    out += fmt::format("{},average,,{},{},{},,,,\n", cond.samples, full(cond.average.intercept_deg),
                       full(cond.average.slope_dps), full(cond.average.r2));
    if (cond.standard_error) {
      out += fmt::format("{},standard_error,,{},{},{},,,,\n", cond.samples, full(cond.standard_error->intercept_deg),
                         full(cond.standard_error->slope_dps), full(cond.standard_error->r2));
    } else {
      out += fmt::format("{},standard_error,,,,,,,,\n", cond.samples);
    }
    out += fmt::format("{},max_slope,,,{},,,,,\n", cond.samples, full(cond.max_slope_dps));
  }
  if (c.reduction) {
    const Reduction& r = *c.reduction;
    out += fmt::format("{},average_slope_reduction,,,,,,,{},{}\n", r.from_samples, r.to_samples,
                       full(r.average_slope_percent));
    out += fmt::format("{},max_slope_reduction,,,,,,,{},{}\n", r.from_samples, r.to_samples,
                       full(r.max_slope_percent));
  }
  return out;
}

Result<void> write_output(const std::string& path, const std::string& text) {
  if (path == "-") {
    if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0) {
      return make_error(Errc::io_error, "stdout: write failed");
    }
    return {};
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return make_error(Errc::io_error, fmt::format("{}: cannot create: {}", path, std::strerror(errno)));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    return make_error(Errc::io_error,
                      fmt::format("{}: write failed: {}", path, std::strerror(ok ? errno : write_errno)));
  }
  return {};
}

}  // namespace gyro::report
