// The accelerometer's part of gyro-report allan (see allan_imu.h).
#include "allan_imu.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <vector>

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
