// gyro-report allan on an IMU stream: what the accelerometer columns add to
// the gyro's output (allan_command.cpp), kept apart from it. An accel column
// (ax_g, ay_g, az_g, in g) gets the same curve and IEEE 952 fit as a gyro
// column; this module says its terms in the accelerometer's units
// (gyro/accel_noise_terms.h; their lines and means: allan_term_text.h), the
// accelerometer figure's file and words, and wires --kalibr to
// gyro/kalibr_imu_yaml.h.
//
//   if (is_accel_column(name)) text += axis_terms_text(fit, reliable, accel_term_table());
//   auto yaml = kalibr_yaml(gyro_axes, accel_axes, tau0_s, "/imu0", KalibrAxes::worst, files);
#pragma once

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "allan_term_text.h"
#include "gyro/allan.h"
#include "gyro/kalibr_imu_yaml.h"
#include "gyro/noise_terms.h"
#include "gyro/result.h"
#include "plot_renderer.h"

namespace CLI {
class App;
}  // namespace CLI

namespace gyro::report {

/// allan's options for the IMU stream (--kalibr ...), as parsed.
struct AllanImuArgs {
  std::string kalibr_path;         ///< --kalibr FILE.yaml (empty: none)
  std::string rostopic = "/imu0";  ///< --kalibr-rostopic
  std::string axes = "worst";      ///< --kalibr-axes worst|mean
};

/// Adds --kalibr, --kalibr-rostopic and --kalibr-axes to allan's `app`.
void add_allan_imu_options(CLI::App& app, AllanImuArgs& args);

/// True for an IMU stream's accelerometer columns: ax_g, ay_g, az_g.
[[nodiscard]] bool is_accel_column(std::string_view name) noexcept;

/// Turns allan's figure of the accel columns into the accelerometer's: its
/// title and a y axis in g.
void make_accel_figure(Plot& plot);

/// Where the accelerometer figure goes when `plot_path` gets the gyro's:
/// "allan.svg" -> "allan-accel.svg" (the suffix before the extension).
std::string accel_plot_path(const std::string& plot_path);

/// Kalibr's imu.yaml text from the gyro and accel axes (gyro/kalibr_imu_yaml.h;
/// update rate 1 / tau0_s); its errors (no accel or gyro axis, bad topic).
Result<std::string> kalibr_yaml(std::span<const AxisFit> gyro, std::span<const AxisFit> accel, double tau0_s,
                                const std::string& rostopic, KalibrAxes axes, const std::string& source);

}  // namespace gyro::report
