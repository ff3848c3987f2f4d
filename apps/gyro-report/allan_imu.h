// gyro-report allan on an IMU stream: what the accelerometer columns add to
// the gyro's output (allan_command.cpp), kept apart from it. An accel column
// (ax_g, ay_g, az_g, in g) gets the same curve and IEEE 952 fit as a gyro
// column; this module says its terms in the accelerometer's units
// (gyro/accel_noise_terms.h), their mean over the accel axes, the
// accelerometer figure's file and words, and wires --kalibr to
// gyro/kalibr_imu_yaml.h.
//
//   if (is_accel_column(name)) text += accel_terms_text(fit);
//   auto yaml = kalibr_yaml(gyro_axes, accel_axes, tau0_s, "/imu0", KalibrAxes::worst, files);
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "gyro/allan.h"
#include "gyro/kalibr_imu_yaml.h"
#include "gyro/noise_terms.h"
#include "gyro/result.h"
#include "plot_renderer.h"

namespace gyro::report {

/// allan's options for the IMU stream (--kalibr ...), as parsed.
struct AllanImuArgs {
  std::string kalibr_path;         ///< --kalibr FILE.yaml (empty: none)
  std::string rostopic = "/imu0";  ///< --kalibr-rostopic
  std::string axes = "worst";      ///< --kalibr-axes worst|mean
};

/// Adds --kalibr, --kalibr-rostopic and --kalibr-axes to allan's `app`.
void add_allan_imu_options(CLI::App& app, AllanImuArgs& args);

/// One analysed column: its name, curve and fit (both outliving the view),
/// and whether the fit's check passed (allan_fit_window.h).
struct AxisFit {
  std::string_view name;
  const AllanCurve* curve = nullptr;
  const NoiseFit* fit = nullptr;
  bool reliable = true;
};

/// True for an IMU stream's accelerometer columns: ax_g, ay_g, az_g.
[[nodiscard]] bool is_accel_column(std::string_view name) noexcept;

/// The fitted term lines of one accel column (after the "IEEE 952 noise
/// terms fitted ..." line), each ending in '\n'; an unresolved term says so,
/// and with `reliable` false each resolved term's label starts
/// "(unreliable) ", as a gyro column's does.
std::string accel_terms_text(const NoiseFit& fit, bool reliable = true);

/// Each accel term's mean over `axes` (at least one), a block of lines
/// starting with an empty one. Axes whose fit is unreliable are named in an
/// "UNRELIABLE" line, and a mean that takes a term from one is marked
/// "(unreliable)", so no mark is lost in the mean.
std::string accel_mean_text(std::span<const AxisFit> axes);

/// The names of `axes` whose fit is unreliable, for the mean's JSON
/// ("..._unreliable_on").
nlohmann::ordered_json unreliable_axes_json(std::span<const AxisFit> axes);

/// The line naming the unreliable axes of a mean (ending in '\n'), empty
/// when every axis is reliable.
std::string unreliable_mean_line(std::span<const AxisFit> axes);

/// Whether the mean of a term over `axes` takes a resolved value from an
/// unreliable axis (index by NoiseTerm).
[[nodiscard]] bool mean_takes_unreliable(std::span<const AxisFit> axes, NoiseTerm term) noexcept;

/// The members "noise_terms" and "noise_terms_labelled" of one accel
/// column (describe_accel()'s names), set in `o`.
void add_accel_terms_json(const NoiseFit& fit, nlohmann::ordered_json& o);

/// {name: mean over `axes`} of every describe_accel() name (at least one axis).
nlohmann::ordered_json accel_mean_json(std::span<const AxisFit> axes);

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
