// The accelerometer's part of gyro-report allan (see allan_imu.h).
#include "allan_imu.h"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "allan_fit_window.h"
#include "gyro/accel_noise_terms.h"

namespace gyro::report {

void add_allan_imu_options(CLI::App& app, AllanImuArgs& a) {
  app.add_option("--kalibr", a.kalibr_path,
                 "write Kalibr's imu.yaml to FILE (an IMU stream with gyro and accelerometer columns; the "
                 "values as measured, not inflated)")
      ->type_name("FILE.yaml");
  app.add_option("--kalibr-rostopic", a.rostopic, "the rostopic written in the imu.yaml (default /imu0)")
      ->type_name("TOPIC")
      ->check(CLI::Validator(
          [](const std::string& t) {
            auto ok = check_kalibr_rostopic(t);
            return ok ? std::string() : ok.error().message;
          },
          "TOPIC"));
  app.add_option("--kalibr-axes", a.axes,
                 "the imu.yaml's values from the worst axis (the largest value, default) or the mean of the "
                 "axes")
      ->type_name("worst|mean")
      ->check(CLI::IsMember({"worst", "mean"}));
}

bool is_accel_column(std::string_view name) noexcept {
  return name == "ax_g" || name == "ay_g" || name == "az_g";
}

std::string accel_terms_text(const NoiseFit& fit, bool reliable) {
  std::string out;
  for (const TermValue& t : describe_accel(fit.terms)) {
    const LabelledValue& v = t.value;
    const bool resolved = fit.resolved[static_cast<std::size_t>(t.term)];
    const std::string value = term_value_text(fit, t.term, v.value, v.unit);
    const std::string label =
        resolved && !reliable ? "(unreliable) " + std::string(v.label) : std::string(v.label);
    out += fmt::format("  {:<58} {}\n", label, value);
    if (v.name == "accel_ramp_g_per_s") out += "  in the units users quote (g0 = 9.80665 m/s^2):\n";
  }
  out +=
      "  (bias instability is the curve's flat floor, not a random walk; Kalibr has no bias instability)\n";
  return out;
}

namespace {

struct Mean {
  TermValue value;
  std::vector<std::string_view> unresolved_on;
};

std::vector<Mean> means(std::span<const AxisFit> axes) {
  std::vector<Mean> m;
  for (const TermValue& v : describe_accel(axes.front().fit->terms)) m.push_back({v, {}});
  for (Mean& x : m) x.value.value.value = 0.0;
  for (const AxisFit& a : axes) {
    const auto d = describe_accel(a.fit->terms);
    for (std::size_t i = 0; i < m.size(); ++i) {
      m[i].value.value.value += d[i].value.value / static_cast<double>(axes.size());
      if (!a.fit->resolved[static_cast<std::size_t>(d[i].term)]) m[i].unresolved_on.push_back(a.name);
    }
  }
  return m;
}

}  // namespace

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

std::string accel_mean_text(std::span<const AxisFit> axes) {
  std::string names;
  for (const AxisFit& a : axes) names += fmt::format("{}{}", names.empty() ? "" : ", ", a.name);
  std::string out = fmt::format("\nIEEE 952 accelerometer noise terms, mean over the axes ({}):\n", names);
  out += unreliable_mean_line(axes);
  for (const Mean& m : means(axes)) {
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
    if (v.name == "accel_ramp_g_per_s") out += "  in the units users quote (g0 = 9.80665 m/s^2):\n";
  }
  return out;
}

void add_accel_terms_json(const NoiseFit& fit, nlohmann::ordered_json& o) {
  using nlohmann::ordered_json;
  ordered_json terms = ordered_json::object();
  ordered_json labelled = ordered_json::array();
  for (const TermValue& t : describe_accel(fit.terms)) {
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

nlohmann::ordered_json accel_mean_json(std::span<const AxisFit> axes) {
  nlohmann::ordered_json o = nlohmann::ordered_json::object();
  for (const Mean& m : means(axes)) o[m.value.value.name] = m.value.value.value;
  return o;
}

void make_accel_figure(Plot& plot) {
  plot.title = "Accelerometer: Allan deviation (overlapping) and the fitted IEEE 952 terms";
  plot.y_label = "Allan deviation sigma(tau) (g)";
}

std::string accel_plot_path(const std::string& plot_path) {
  const auto slash = plot_path.find_last_of('/');
  const auto dot = plot_path.rfind('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return plot_path + "-accel";
  return plot_path.substr(0, dot) + "-accel" + plot_path.substr(dot);
}

Result<std::string> kalibr_yaml(std::span<const AxisFit> gyro, std::span<const AxisFit> accel, double tau0_s,
                                const std::string& rostopic, KalibrAxes axes, const std::string& source) {
  KalibrInput in;
  auto take = [](std::span<const AxisFit> from, std::vector<KalibrAxis>& to) {
    for (const AxisFit& a : from) to.push_back({std::string(a.name), *a.fit, a.curve->points});
  };
  take(gyro, in.gyro);
  take(accel, in.accel);
  in.update_rate_hz = tau0_s > 0.0 ? 1.0 / tau0_s : 0.0;
  in.rostopic = rostopic;
  in.axes = axes;
  in.source = source;
  auto k = kalibr_imu(in);
  if (!k) return std::move(k).error();
  return kalibr_imu_yaml(*k);
}

}  // namespace gyro::report
