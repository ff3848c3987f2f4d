// IEEE 952 terms by non-negative, iteratively reweighted least squares on
// sigma^2 (the method: docs/allan.md, section 3, "How the terms are fitted").
#include "gyro/noise_terms.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "gyro/filter_bend.h"
#include "gyro/noise_term_names.h"

namespace gyro {
std::array<double, kNoiseTermCount> noise_term_values(const NoiseTerms& t) noexcept {
  return {t.quantization_deg,     t.angle_random_walk_dps_rthz,
          t.bias_instability_dps, t.rate_random_walk_dps_rts,
          t.rate_ramp_dps2,       t.gauss_markov.sd_dps};
}

namespace {

constexpr double kFlicker = 2.0 * std::numbers::ln2 / std::numbers::pi;
constexpr int kTerms = static_cast<int>(kNoiseTermCount);
constexpr int kGaussMarkov = static_cast<int>(NoiseTerm::gauss_markov);

/// Allan variance of a unit-variance Gauss-Markov bias of correlation time
/// t_s (the header's g_T); 0 without one.
double gauss_markov_avar(double tau, double t_s) {
  if (!(t_s > 0.0)) return 0.0;
  const double x = tau / t_s;
  // 1 - (3 - 4 e^-x + e^-2x) / (2x) cancels for small x: its series there.
  const double shape = x < 1e-3 ? x * x / 3.0 - x * x * x / 4.0 + 7.0 * x * x * x * x / 60.0
                                : 1.0 - (-4.0 * std::expm1(-x) + std::expm1(-2.0 * x)) / (2.0 * x);
  return 2.0 * t_s / tau * shape;
}

/// Basis of sigma^2 for the squared coefficients (Q^2, N^2, B^2, K^2, R^2,
/// s^2), the last for a Gauss-Markov bias of correlation time gm_tau_s.
double basis(int j, double tau, const WhiteNoiseFilter& filter, double gm_tau_s) {
  switch (j) {
    case 0:
      return 3.0 / (tau * tau);
    case 1:
      return filter.known() ? sampled_filtered_white_avar_shape(tau, filter.bandwidth_hz, filter.tau0_s) / tau
                            : 1.0 / tau;
    case 2:
      return kFlicker;
    case 3:
      return tau / 3.0;
    case 4:
      return tau * tau / 2.0;
    default:
      return gauss_markov_avar(tau, gm_tau_s);
  }
}

std::array<double, kNoiseTermCount> coefficients(const NoiseTerms& t) {
  std::array<double, kNoiseTermCount> c = noise_term_values(t);
  for (double& v : c) v *= v;
  return c;
}

/// Lawson-Hanson non-negative least squares: min |A x - b|, x >= 0.
/// Returns false when a subproblem is rank deficient.
bool nnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, std::vector<bool>& active) {
  const Eigen::Index n = a.cols();
  x = Eigen::VectorXd::Zero(n);
  active.assign(static_cast<std::size_t>(n), false);
  const double tol = 1e-12 * a.norm() * b.norm();
  for (int outer = 0; outer < 50; ++outer) {
    const Eigen::VectorXd w = a.transpose() * (b - a * x);
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!active[static_cast<std::size_t>(j)] && w(j) > tol && (best < 0 || w(j) > w(best))) best = j;
    if (best < 0) return true;
    active[static_cast<std::size_t>(best)] = true;
    for (int inner = 0; inner < 50; ++inner) {
      std::vector<Eigen::Index> idx;
      for (Eigen::Index j = 0; j < n; ++j)
        if (active[static_cast<std::size_t>(j)]) idx.push_back(j);
      Eigen::MatrixXd ap(a.rows(), static_cast<Eigen::Index>(idx.size()));
      for (std::size_t k = 0; k < idx.size(); ++k) ap.col(static_cast<Eigen::Index>(k)) = a.col(idx[k]);
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(ap);
      qr.setThreshold(1e-10);
      if (qr.rank() < ap.cols()) return false;
      const Eigen::VectorXd zp = qr.solve(b);
      Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
      for (std::size_t k = 0; k < idx.size(); ++k) z(idx[k]) = zp(static_cast<Eigen::Index>(k));
      bool feasible = true;
      for (Eigen::Index j : idx) feasible = feasible && z(j) > 0.0;
      if (feasible) {
        x = z;
        break;
      }
      double step = 1.0;
      for (Eigen::Index j : idx)
        if (z(j) <= 0.0) step = std::min(step, x(j) / (x(j) - z(j)));
      x += step * (z - x);
      for (Eigen::Index j : idx)
        if (x(j) <= 1e-300) {
          x(j) = 0.0;
          active[static_cast<std::size_t>(j)] = false;
        }
    }
  }
  return true;
}

}  // namespace

bool GaussMarkovBias::valid() const noexcept {
  return std::isfinite(sd_dps) && sd_dps >= 0.0 && (sd_dps == 0.0 || (std::isfinite(tau_s) && tau_s > 0.0));
}

bool WhiteNoiseFilter::known() const noexcept {
  return std::isfinite(bandwidth_hz) && bandwidth_hz > 0.0 && std::isfinite(tau0_s) && tau0_s > 0.0;
}

double noise_term_adev(const NoiseTerms& terms, NoiseTerm term, double tau_s) noexcept {
  if (!(tau_s > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const int j = static_cast<int>(term);
  return std::sqrt(coefficients(terms)[static_cast<std::size_t>(j)] *
                   basis(j, tau_s, {}, terms.gauss_markov.tau_s));
}

double noise_model_adev(const NoiseTerms& terms, double tau_s, const WhiteNoiseFilter& filter) noexcept {
  if (!(tau_s > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const auto c = coefficients(terms);
  double v = 0;
  for (int j = 0; j < kTerms; ++j)
    v += c[static_cast<std::size_t>(j)] * basis(j, tau_s, filter, terms.gauss_markov.tau_s);
  return std::sqrt(v);
}

namespace {

/// One fit of the selected terms (the file comment's least squares), the
/// Gauss-Markov bias (when selected) at correlation time gm_tau_s, without
/// the leading-term rule. `ss`: the weighted residual sum.
Result<NoiseFit> fit_selected_terms(std::span<const double> tau_s, std::span<const double> adev_dps,
                                    std::span<const double> edf, const NoiseFitOptions& options,
                                    double gm_tau_s, double& ss) {
  if (tau_s.size() != adev_dps.size() || (!edf.empty() && edf.size() != tau_s.size()))
    return make_error(Errc::invalid_argument, fmt::format("noise fit: {} taus, {} deviations, {} EDFs",
                                                          tau_s.size(), adev_dps.size(), edf.size()));
  std::vector<int> cols;
  for (int j = 0; j < kTerms; ++j)
    if (options.fit[static_cast<std::size_t>(j)] && (j != kGaussMarkov || gm_tau_s > 0.0)) cols.push_back(j);
  if (cols.empty()) return make_error(Errc::invalid_argument, "noise fit: no term selected");

  std::vector<std::size_t> use;
  for (std::size_t i = 0; i < tau_s.size(); ++i) {
    if (!(std::isfinite(tau_s[i]) && tau_s[i] > 0.0 && std::isfinite(adev_dps[i]) && adev_dps[i] > 0.0))
      return make_error(
          Errc::invalid_argument,
          fmt::format("noise fit: point {} has tau {} s and deviation {} deg/s (both must be > 0)", i,
                      tau_s[i], adev_dps[i]));
    if (options.in_window(tau_s[i])) use.push_back(i);
  }
  if (use.size() < 2 || use.size() < cols.size())
    return make_error(
        Errc::too_few_points,
        fmt::format("noise fit: {} point(s) in the tau window for {} term(s)", use.size(), cols.size()));

  const auto rows = static_cast<Eigen::Index>(use.size());
  const auto ncol = static_cast<Eigen::Index>(cols.size());
  Eigen::MatrixXd f(rows, ncol);
  Eigen::VectorXd y(rows), nu(rows);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const std::size_t i = use[static_cast<std::size_t>(r)];
    for (Eigen::Index c = 0; c < ncol; ++c)
      f(r, c) = basis(cols[static_cast<std::size_t>(c)], tau_s[i], options.white_filter, gm_tau_s);
    y(r) = adev_dps[i] * adev_dps[i];
    nu(r) = (options.use_edf && !edf.empty() && edf[i] > 0.0 && std::isfinite(edf[i])) ? edf[i] : 2.0;
  }

  {
    // The selected terms must be separable on these taus (full column rank
    // of the relative design), whatever the active set ends up being.
    Eigen::MatrixXd rel = f;
    for (Eigen::Index r = 0; r < rows; ++r) rel.row(r) /= y(r);
    for (Eigen::Index c = 0; c < ncol; ++c) rel.col(c) /= rel.col(c).norm();
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(rel);
    qr.setThreshold(1e-9);
    if (qr.rank() < ncol)
      return make_error(
          Errc::rank_deficient,
          fmt::format("noise fit: {} point(s) at these taus cannot separate the {} selected terms "
                      "(rank-deficient design)",
                      use.size(), cols.size()));
  }
  Eigen::VectorXd model = y;  // first round: weights from the data
  Eigen::VectorXd x;
  std::vector<bool> active;
  Eigen::MatrixXd a(rows, ncol);
  Eigen::VectorXd b(rows);
  Eigen::VectorXd scale(ncol);
  for (int round = 0; round < 4; ++round) {
    for (Eigen::Index r = 0; r < rows; ++r) {
      const double sd = model(r) * std::sqrt(2.0 / nu(r));  // sd of the sigma^2 estimate
      a.row(r) = f.row(r) / sd;
      b(r) = y(r) / sd;
    }
    for (Eigen::Index c = 0; c < ncol; ++c) {
      scale(c) = a.col(c).norm();
      a.col(c) /= scale(c);
    }
    if (!nnls(a, b, x, active))
      return make_error(Errc::rank_deficient,
                        "noise fit: the taus cannot separate the selected terms (rank-deficient design)");
    model = f * x.cwiseQuotient(scale);
    for (Eigen::Index r = 0; r < rows; ++r)
      model(r) = std::max(model(r), 1e-6 * y(r));  // keep weights finite
  }
  const Eigen::VectorXd coef = x.cwiseQuotient(scale);

  NoiseFit out;
  out.points_used = use.size();
  std::array<double, kNoiseTermCount> c5{};
  std::size_t resolved = 0;
  for (Eigen::Index c = 0; c < ncol; ++c) {
    const auto j = static_cast<std::size_t>(cols[static_cast<std::size_t>(c)]);
    c5[j] = coef(c);
    out.resolved[j] = active[static_cast<std::size_t>(c)] && coef(c) > 0.0;
    if (out.resolved[j]) ++resolved;
  }
  out.terms.quantization_deg = std::sqrt(c5[0]);
  out.terms.angle_random_walk_dps_rthz = std::sqrt(c5[1]);
  out.terms.bias_instability_dps = std::sqrt(c5[2]);
  out.terms.rate_random_walk_dps_rts = std::sqrt(c5[3]);
  out.terms.rate_ramp_dps2 = std::sqrt(c5[4]);
  if (out.resolved[static_cast<std::size_t>(kGaussMarkov)])
    out.terms.gauss_markov = {std::sqrt(c5[static_cast<std::size_t>(kGaussMarkov)]), gm_tau_s};

  ss = (a * x - b).squaredNorm();
  const double dof = static_cast<double>(use.size()) - static_cast<double>(resolved);
  out.reduced_chi2 = dof > 0 ? ss / dof : 0.0;
  // Standard errors from the active set's covariance (scaled columns).
  std::vector<Eigen::Index> idx;
  for (Eigen::Index c = 0; c < ncol; ++c)
    if (out.resolved[static_cast<std::size_t>(cols[static_cast<std::size_t>(c)])]) idx.push_back(c);
  if (!idx.empty()) {
    Eigen::MatrixXd ap(rows, static_cast<Eigen::Index>(idx.size()));
    for (std::size_t k = 0; k < idx.size(); ++k) ap.col(static_cast<Eigen::Index>(k)) = a.col(idx[k]);
    const Eigen::MatrixXd cov = (ap.transpose() * ap).inverse() * std::max(1.0, out.reduced_chi2);
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      const auto j = static_cast<std::size_t>(cols[static_cast<std::size_t>(idx[k])]);
      const double se_c = std::sqrt(std::max(0.0, cov(kk, kk))) / scale(idx[k]);
      out.standard_error[j] = se_c / (2.0 * std::sqrt(c5[j]));  // d sqrt(c) = dc / (2 sqrt c)
    }
  }
  return out;
}

/// The resolved term that leads the model at none of the fitted taus known
/// well enough (EDF >= lead_min_edf; every fitted tau when none is, or
/// without EDFs) and, of those, the one that comes least close to leading;
/// -1 when every resolved term leads somewhere, or only one is left.
int weakest_unshown_term(const NoiseFit& fit, std::span<const double> tau_s, std::span<const double> edf,
                         const NoiseFitOptions& options) {
  const auto in_window = [&](std::size_t i) { return options.in_window(tau_s[i]); };
  const bool weigh = options.use_edf && !edf.empty();
  bool any_known = false;
  for (std::size_t i = 0; i < tau_s.size() && weigh; ++i)
    any_known = any_known || (in_window(i) && edf[i] >= options.lead_min_edf);
  const auto counts = [&](std::size_t i) {
    return in_window(i) && (!any_known || edf[i] >= options.lead_min_edf);
  };
  const auto c = coefficients(fit.terms);
  int weakest = -1;
  int left = 0;
  double weakest_share = 1.0;  // a term's best ratio to the largest other term; < 1: never leads
  const double gm_tau = fit.terms.gauss_markov.tau_s;
  for (int j = 0; j < kTerms; ++j) {
    if (!fit.resolved[static_cast<std::size_t>(j)]) continue;
    ++left;
    double share = 0.0;
    for (std::size_t i = 0; i < tau_s.size(); ++i) {
      if (!counts(i)) continue;
      double others = 0.0;
      for (int k = 0; k < kTerms; ++k)
        if (k != j)
          others = std::max(
              others, c[static_cast<std::size_t>(k)] * basis(k, tau_s[i], options.white_filter, gm_tau));
      const double own = c[static_cast<std::size_t>(j)] * basis(j, tau_s[i], options.white_filter, gm_tau);
      share = std::max(share, others > 0.0 ? own / others : std::numeric_limits<double>::infinity());
    }
    if (share < weakest_share) {
      weakest_share = share;
      weakest = j;
    }
  }
  return left > 1 ? weakest : -1;
}

/// True when the white term leads the model at a fitted tau below the
/// Gauss-Markov bias's T.
bool white_leads_below(const NoiseFit& fit, std::span<const double> tau_s, const NoiseFitOptions& options) {
  const auto c = coefficients(fit.terms);
  const double t = fit.terms.gauss_markov.tau_s;
  constexpr int kWhite = static_cast<int>(NoiseTerm::angle_random_walk);
  for (const double tau : tau_s) {
    if (!(options.in_window(tau) && tau < t)) continue;
    const double white = c[kWhite] * basis(kWhite, tau, options.white_filter, t);
    bool leads = white > 0.0;
    for (int k = 0; k < kTerms && leads; ++k)
      if (k != kWhite)
        leads = c[static_cast<std::size_t>(k)] * basis(k, tau, options.white_filter, t) < white;
    if (leads) return true;
  }
  return false;
}

/// True when the fitted model falls after the Gauss-Markov bias's peak
/// (1.893 T): at a fitted tau above it the model's Allan deviation is 10 %
/// or more below its value at the peak. A bump is a rise and a fall; a
/// record too short to show the fall has seen a knee, which a bias of a
/// shorter T and a rate random walk fit as well as the true one.
bool model_falls_after_peak(const NoiseFit& fit, std::span<const double> tau_s,
                            const NoiseFitOptions& options) {
  const double peak = 1.893 * fit.terms.gauss_markov.tau_s;
  const double at_peak = noise_model_adev(fit.terms, peak, options.white_filter);
  for (const double tau : tau_s)
    if (tau > peak && options.in_window(tau) &&
        noise_model_adev(fit.terms, tau, options.white_filter) <= 0.9 * at_peak)
      return true;
  return false;
}

/// The fit with the Gauss-Markov bias's T scanned (fit_noise_terms' contract),
/// or without it when it is not selected, cannot be fitted on these points,
/// or is left out (NoiseFit::gauss_markov_left_out).
Result<NoiseFit> fit_scanning_gauss_markov(std::span<const double> tau_s, std::span<const double> adev_dps,
                                           std::span<const double> edf, const NoiseFitOptions& options) {
  constexpr auto g = static_cast<std::size_t>(kGaussMarkov);
  double ss = 0;
  NoiseFitOptions without = options;
  without.fit[g] = false;
  if (!options.fit[g]) return fit_selected_terms(tau_s, adev_dps, edf, without, 0.0, ss);
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (std::size_t i = 0; i < tau_s.size() && i < adev_dps.size(); ++i)
    if (std::isfinite(tau_s[i]) && tau_s[i] > 0.0 && options.in_window(tau_s[i])) {
      lo = std::min(lo, tau_s[i]);
      hi = std::max(hi, tau_s[i]);
    }
  const double t_max = hi / 3.0;  // the peak (1.89 T) and some of the fall inside the curve
  if (!(t_max > lo)) return fit_selected_terms(tau_s, adev_dps, edf, without, 0.0, ss);

  constexpr double kPerDecade = 16.0;
  const int steps = std::max(2, static_cast<int>(std::ceil(std::log10(t_max / lo) * kPerDecade)));
  const double h = std::log(t_max / lo) / steps;  // grid step in ln T
  std::vector<double> sums(static_cast<std::size_t>(steps) + 1, std::numeric_limits<double>::quiet_NaN());
  std::optional<NoiseFit> best;
  double best_ss = std::numeric_limits<double>::infinity(), best_t = 0.0;
  std::size_t best_k = 0;
  for (std::size_t k = 0; k < sums.size(); ++k) {
    const double t = lo * std::exp(h * static_cast<double>(k));
    Result<NoiseFit> r = fit_selected_terms(tau_s, adev_dps, edf, options, t, ss);
    if (!r) continue;  // e.g. too few points for one more term, or T collinear with another term here
    sums[k] = ss;
    if (ss < best_ss) {
      best_ss = ss;
      best_t = t;
      best_k = k;
      best = std::move(*r);
    }
  }
  if (!best || !best->resolved[g]) return fit_selected_terms(tau_s, adev_dps, edf, without, 0.0, ss);
  const auto leave_out = [&](std::string why) -> Result<NoiseFit> {
    Result<NoiseFit> r = fit_selected_terms(tau_s, adev_dps, edf, without, 0.0, ss);
    if (r) r->gauss_markov_left_out = std::move(why);
    return r;
  };
  if (best_k == 0 || best_k + 1 == sums.size())
    return leave_out("its best correlation time is at the end of the scanned range: the curve shows no bump");

  // Refine between the neighbours: the vertex of the parabola through the
  // three sums, in ln T.
  const double s0 = sums[best_k - 1], s1 = sums[best_k], s2 = sums[best_k + 1];
  const double curvature = s0 - 2.0 * s1 + s2;
  if (std::isfinite(curvature) && curvature > 0.0) {
    const double t = best_t * std::exp(0.5 * h * (s0 - s2) / curvature);
    Result<NoiseFit> r = fit_selected_terms(tau_s, adev_dps, edf, options, t, ss);
    if (r && r->resolved[g] && ss < best_ss) {
      best_ss = ss;
      best = std::move(*r);
    }
  }
  if (!model_falls_after_peak(*best, tau_s, options))
    return leave_out(
        "the curve does not fall after its peak within the fitted taus: a rise that may never "
        "turn, which the record is too short to tell from a rate random walk");
  if (!white_leads_below(*best, tau_s, options))
    return leave_out(
        "the white noise leads at no fitted tau below its correlation time: a filter's bend, not "
        "a bias");

  return std::move(*best);
}

}  // namespace

Result<NoiseFit> fit_noise_terms(std::span<const double> tau_s, std::span<const double> adev_dps,
                                 std::span<const double> edf, const NoiseFitOptions& options) {
  NoiseFitOptions round = options;
  std::array<bool, kNoiseTermCount> not_leading{};
  std::string gauss_markov_left_out;
  for (;;) {
    Result<NoiseFit> fit = fit_scanning_gauss_markov(tau_s, adev_dps, edf, round);
    if (fit && !fit->gauss_markov_left_out.empty()) {
      // Left out once, left out for the rounds below too (no rescan).
      round.fit[static_cast<std::size_t>(kGaussMarkov)] = false;
      gauss_markov_left_out = fit->gauss_markov_left_out;
    }
    if (fit) fit->gauss_markov_left_out = gauss_markov_left_out;
    if (!fit || !options.leading_terms_only) return fit;
    const int drop = weakest_unshown_term(*fit, tau_s, edf, round);
    if (drop < 0) {
      fit->not_leading = not_leading;
      return fit;
    }
    // Refit without it: its share of the curve goes back to the terms that
    // the data do show, rather than staying as a small, unfounded value.
    round.fit[static_cast<std::size_t>(drop)] = false;
    not_leading[static_cast<std::size_t>(drop)] = true;
  }
}

Result<NoiseFit> fit_noise_terms(std::span<const AllanPoint> points, const NoiseFitOptions& options) {
  std::vector<double> tau, dev, edf;
  tau.reserve(points.size());
  dev.reserve(points.size());
  edf.reserve(points.size());
  for (const AllanPoint& p : points) {
    tau.push_back(p.tau_s);
    dev.push_back(p.adev_dps);
    edf.push_back(p.edf);
  }
  return fit_noise_terms(tau, dev, edf, options);
}

NoiseTermsUserUnits user_units(const NoiseTerms& t) noexcept {
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  NoiseTermsUserUnits u;
  u.angle_random_walk_deg_per_sqrt_h = t.angle_random_walk_dps_rthz * 60.0;
  u.bias_instability_deg_per_h = t.bias_instability_dps * 3600.0;
  u.rate_random_walk_deg_per_h_per_sqrt_h = t.rate_random_walk_dps_rts * 3600.0 * 60.0;
  u.quantization_arcsec = t.quantization_deg * 3600.0;
  u.rate_ramp_deg_per_h2 = t.rate_ramp_dps2 * 3600.0 * 3600.0;
  u.gauss_markov_sd_deg_per_h = t.gauss_markov.sd_dps * 3600.0;
  u.kalibr_gyroscope_noise_density = t.angle_random_walk_dps_rthz * kDegToRad;
  u.kalibr_gyroscope_random_walk = t.rate_random_walk_dps_rts * kDegToRad;
  return u;
}

std::vector<LabelledValue> describe(const NoiseTerms& t) {
  const NoiseTermsUserUnits u = user_units(t);
  return {
      {kNoiseTermFieldNames[0], "quantisation noise Q", t.quantization_deg, "deg"},
      {kNoiseTermFieldNames[1], "angle random walk N (white rate noise density)",
       t.angle_random_walk_dps_rthz, "deg/s/sqrt(Hz)"},
      {kNoiseTermFieldNames[2], "bias instability B (flicker floor, not a random walk)",
       t.bias_instability_dps, "deg/s"},
      {kNoiseTermFieldNames[3], "rate random walk K (random walk of the bias)", t.rate_random_walk_dps_rts,
       "deg/s/sqrt(s)"},
      {kNoiseTermFieldNames[4], "rate ramp R", t.rate_ramp_dps2, "deg/s^2"},
      {kNoiseTermFieldNames[5], "Gauss-Markov bias sd (a correlated bias, beyond IEEE 952)",
       t.gauss_markov.sd_dps, "deg/s"},
      {kNoiseTermFieldNames[6], "Gauss-Markov bias correlation time T", t.gauss_markov.tau_s, "s"},
      {"angle_random_walk_deg_per_sqrt_h", "angle random walk N", u.angle_random_walk_deg_per_sqrt_h,
       "deg/sqrt(h)"},
      {"bias_instability_deg_per_h", "bias instability B", u.bias_instability_deg_per_h, "deg/h"},
      {"rate_random_walk_deg_per_h_per_sqrt_h", "rate random walk K", u.rate_random_walk_deg_per_h_per_sqrt_h,
       "deg/h/sqrt(h)"},
      {"quantization_arcsec", "quantisation noise Q", u.quantization_arcsec, "arcsec"},
      {"rate_ramp_deg_per_h2", "rate ramp R", u.rate_ramp_deg_per_h2, "deg/h^2"},
      {"gauss_markov_sd_deg_per_h", "Gauss-Markov bias sd", u.gauss_markov_sd_deg_per_h, "deg/h"},
      {"gyroscope_noise_density", "Kalibr gyroscope_noise_density (from N)", u.kalibr_gyroscope_noise_density,
       "rad/s/sqrt(Hz)"},
      {"gyroscope_random_walk", "Kalibr gyroscope_random_walk (from K)", u.kalibr_gyroscope_random_walk,
       "rad/s^2/sqrt(Hz)"},
  };
}

}  // namespace gyro
