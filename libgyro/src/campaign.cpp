// Runs -> conditions -> reduction. See gyro/campaign.h.
#include "gyro/campaign.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <tuple>
#include <utility>

#include "gyro/aggregate.h"

namespace gyro {

RunFit RunFit::from_fit(int samples, int round, const LinearFit& fit, std::string source) {
  RunFit r;
  r.samples = samples;
  r.round = round;
  r.intercept_deg = fit.intercept;
  r.slope_dps = fit.slope;
  r.r2 = fit.r2;
  r.points = fit.points;
  r.source = std::move(source);
  return r;
}

namespace {

Result<void> check_run(const RunFit& r) {
  if (r.samples < 1 || r.round < 1) {
    return make_error(Errc::invalid_argument,
                      fmt::format("{}: samples and round must be >= 1, got samples {} round {}", r.source, r.samples,
                                  r.round));
  }
  if (!std::isfinite(r.intercept_deg) || !std::isfinite(r.slope_dps) || !std::isfinite(r.r2)) {
    return make_error(Errc::invalid_argument,
                      fmt::format("{}: coefficients must be finite, got intercept {} slope {} r2 {}", r.source,
                                  r.intercept_deg, r.slope_dps, r.r2));
  }
  return {};
}

Result<Condition> aggregate_condition(int samples, std::vector<RunFit> runs) {
  Condition c;
  c.samples = samples;
  c.runs = std::move(runs);
  std::vector<double> intercept, slope, r2;
  for (const RunFit& r : c.runs) {
    intercept.push_back(r.intercept_deg);
    slope.push_back(r.slope_dps);
    r2.push_back(r.r2);
  }
  auto si = summarize(intercept);
  auto ss = summarize(slope);
  auto sr = summarize(r2);
  if (!si) return si.error();
  if (!ss) return ss.error();
  if (!sr) return sr.error();
  c.average = Coefficients{si->mean, ss->mean, sr->mean};
  if (si->standard_error) {
    c.standard_error = Coefficients{*si->standard_error, *ss->standard_error, *sr->standard_error};
  }
  c.max_slope_dps = ss->max;
  return c;
}

}  // namespace

Result<Campaign> build_campaign(std::vector<RunFit> runs) {
  if (runs.empty()) return make_error(Errc::too_few_points, "a campaign needs at least one run, got none");
  for (const RunFit& r : runs) {
    if (auto ok = check_run(r); !ok) return ok.error();
  }
  // Stable: equal keys keep their input order, so a duplicate's message names
  // the sources in the order they were given.
  std::stable_sort(runs.begin(), runs.end(), [](const RunFit& a, const RunFit& b) {
    return std::tie(a.samples, a.round) < std::tie(b.samples, b.round);
  });
  for (std::size_t i = 1; i < runs.size(); ++i) {
    if (runs[i].samples == runs[i - 1].samples && runs[i].round == runs[i - 1].round) {
      return make_error(Errc::duplicate_run,
                        fmt::format("two runs with samples {} and round {}: {} and {}", runs[i].samples,
                                    runs[i].round, runs[i - 1].source, runs[i].source));
    }
  }

  Campaign campaign;
  for (std::size_t begin = 0; begin < runs.size();) {
    std::size_t end = begin;
    while (end < runs.size() && runs[end].samples == runs[begin].samples) ++end;
    std::vector<RunFit> group(std::make_move_iterator(runs.begin() + static_cast<std::ptrdiff_t>(begin)),
                           std::make_move_iterator(runs.begin() + static_cast<std::ptrdiff_t>(end)));
    const int samples = group.front().samples;
    auto cond = aggregate_condition(samples, std::move(group));
    if (!cond) return cond.error();
    campaign.conditions.push_back(std::move(*cond));
    begin = end;
  }

  if (campaign.conditions.size() >= 2) {
    const Condition& from = campaign.conditions.front();
    const Condition& to = campaign.conditions.back();
    auto avg = reduction_percent(from.average.slope_dps, to.average.slope_dps);
    if (!avg) {
      return make_error(Errc::invalid_argument,
                        fmt::format("reduction of the average slope from N={} to N={}: {}", from.samples,
                                    to.samples, avg.error().message));
    }
    auto max = reduction_percent(from.max_slope_dps, to.max_slope_dps);
    if (!max) {
      return make_error(Errc::invalid_argument,
                        fmt::format("reduction of the maximum slope from N={} to N={}: {}", from.samples,
                                    to.samples, max.error().message));
    }
    campaign.reduction = Reduction{from.samples, to.samples, *avg, *max};
  }
  return campaign;
}

}  // namespace gyro
