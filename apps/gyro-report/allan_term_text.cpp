// allan's term lines and their means (see allan_term_text.h).
#include "allan_term_text.h"

#include <fmt/format.h>

#include <algorithm>

#include "allan_fit_window.h"
#include "gyro/noise_term_names.h"

namespace gyro::report {
namespace {

std::vector<TermValue> describe_gyro(const NoiseTerms& terms) {
  std::vector<TermValue> out;
  for (const LabelledValue& v : describe(terms)) out.push_back({v, noise_term_of(v.name)});
  return out;
}

constexpr std::string_view kFloorNote =
    "  (bias instability is the curve's flat floor, not a random walk; a Gauss-Markov bias is the bump of a "
    "bias\n   that wanders over its correlation time T; Kalibr has neither)\n";

}  // namespace

const TermTable& gyro_term_table() noexcept {
  static const TermTable table{&describe_gyro, "gauss_markov_tau_s", "  in the units users quote:\n"};
  return table;
}

const TermTable& accel_term_table() noexcept {
  static const TermTable table{&describe_accel, "gauss_markov_tau_s",
                               "  in the units users quote (g0 = 9.80665 m/s^2):\n"};
  return table;
}

std::string axis_terms_text(const NoiseFit& fit, bool reliable, const TermTable& table) {
  std::string out;
  for (const TermValue& t : table.describe(fit.terms)) {
    const LabelledValue& v = t.value;
    const bool resolved = fit.resolved[static_cast<std::size_t>(t.term)];
    const std::string label =
        resolved && !reliable ? "(unreliable) " + std::string(v.label) : std::string(v.label);
    out += fmt::format("  {:<58} {}\n", label, term_value_text(fit, t.term, v.value, v.unit));
    if (v.name == table.units_after) out += table.units_heading;
  }
  return out + std::string(kFloorNote);
}

void add_terms_json(const NoiseFit& fit, const TermTable& table, nlohmann::ordered_json& o) {
  using nlohmann::ordered_json;
  ordered_json terms = ordered_json::object();
  ordered_json labelled = ordered_json::array();
  for (const TermValue& t : table.describe(fit.terms)) {
    const LabelledValue& v = t.value;
    terms[v.name] = v.value;
    labelled.push_back({{"name", v.name},
                        {"label", v.label},
                        {"value", v.value},
                        {"unit", v.unit},
                        {"resolved", static_cast<bool>(fit.resolved[static_cast<std::size_t>(t.term)])}});
  }
  o["noise_terms"] = std::move(terms);
  o["noise_terms_labelled"] = std::move(labelled);
}

std::vector<MeanTerm> mean_terms(std::span<const AxisFit> axes, const TermTable& table) {
  std::vector<MeanTerm> m;
  for (const TermValue& v : table.describe(axes.front().fit->terms)) m.push_back({v, {}});
  for (MeanTerm& x : m) x.value.value.value = 0.0;
  for (const AxisFit& a : axes) {
    const auto d = table.describe(a.fit->terms);
    for (std::size_t i = 0; i < m.size(); ++i) {
      m[i].value.value.value += d[i].value.value / static_cast<double>(axes.size());
      if (!a.fit->resolved[static_cast<std::size_t>(d[i].term)]) m[i].unresolved_on.push_back(a.name);
    }
  }
  return m;
}

std::string mean_terms_text(std::span<const AxisFit> axes, std::string_view what, const TermTable& table) {
  std::string names;
  for (const AxisFit& a : axes) names += fmt::format("{}{}", names.empty() ? "" : ", ", a.name);
  std::string out = fmt::format("\nIEEE 952 {}, mean over the axes ({}):\n", what, names);
  out += unreliable_mean_line(axes);
  for (const MeanTerm& m : mean_terms(axes, table)) {
    const LabelledValue& v = m.value.value;
    const std::string label = mean_takes_unreliable(axes, m.value.term)
                                  ? "(unreliable) " + std::string(v.label)
                                  : std::string(v.label);
    std::string note;
    if (m.unresolved_on.size() == axes.size()) {
      note = " (not resolved on any axis)";
    } else if (!m.unresolved_on.empty()) {
      std::string on;
      for (std::string_view n : m.unresolved_on) on += fmt::format("{}{}", on.empty() ? "" : ", ", n);
      note = fmt::format(" (not resolved on {}: 0 there)", on);
    }
    out += fmt::format("  {:<58} {:.6g} {}{}\n", label, v.value, v.unit, note);
    if (v.name == table.units_after) out += table.units_heading;
  }
  return out;
}

nlohmann::ordered_json mean_terms_json(std::span<const AxisFit> axes, const TermTable& table) {
  nlohmann::ordered_json o = nlohmann::ordered_json::object();
  for (const MeanTerm& m : mean_terms(axes, table)) o[m.value.value.name] = m.value.value.value;
  return o;
}

nlohmann::ordered_json unreliable_axes_json(std::span<const AxisFit> axes) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const AxisFit& a : axes)
    if (!a.reliable) list.push_back(a.name);
  return list;
}

std::string unreliable_mean_line(std::span<const AxisFit> axes) {
  std::string on;
  for (const AxisFit& a : axes)
    if (!a.reliable) on += fmt::format("{}{}", on.empty() ? "" : ", ", a.name);
  if (on.empty()) return {};
  return fmt::format(
      "UNRELIABLE: the terms of {} are unreliable (see that axis's fit), and so is every mean "
      "that takes one of them\n",
      on);
}

bool mean_takes_unreliable(std::span<const AxisFit> axes, NoiseTerm term) noexcept {
  return std::any_of(axes.begin(), axes.end(), [&](const AxisFit& a) {
    return !a.reliable && a.fit->resolved[static_cast<std::size_t>(term)];
  });
}

}  // namespace gyro::report
