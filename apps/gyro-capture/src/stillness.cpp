#include "stillness.h"

#include "gyro/sensor_model.h"

namespace gyro::capture {

double expected_still_sd_dps(std::uint8_t dlpf_cfg) noexcept {
  // The shared sensor model's density is the datasheet's 0.005 deg/s/sqrt(Hz),
  // which gives the real part's measured 0.113 deg/s at DLPF_CFG 0.
  return white_sd_dps(SensorConfig{}.noise_density_dps_rthz, dlpf_cfg);
}

double default_max_stillness_sd_dps(std::uint8_t dlpf_cfg) noexcept {
  return kStillnessNoiseFactor * expected_still_sd_dps(dlpf_cfg);
}

double stillness_sd_dps(const wire::CalibrationFrame& cal, std::uint8_t fs_sel) noexcept {
  const double lsb_per_dps = static_cast<double>(wire::sensitivity_x10(fs_sel)) / 10.0;
  return static_cast<double>(cal.spread_mlsb) * 1e-3 / lsb_per_dps;
}

}  // namespace gyro::capture
