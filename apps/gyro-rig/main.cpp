// gyro-rig: the virtual rig. Runs the gyro-drift firmware ELF in simavr
// (ATmega328P, 16 MHz) with the shared MPU6050 model on its I2C bus and its
// UART0 on a pseudo-terminal, so that any serial program can talk to it like
// to a Nano on /dev/ttyUSB0. docs/rig.md has the whole story.
//
//   gyro-rig --link /tmp/gyro0 &          # then: gyro-capture --port /tmp/gyro0 ...
//   gyro-rig --speed 0 --duration 60 --truth truth.csv --link /tmp/gyro0
//
// Exit codes: 0 after --duration or SIGINT/SIGTERM; 1 bad usage or setup;
// 2 firmware missing or unreadable; 3 the firmware stopped or crashed; 4 an
// I/O failure while running. One stats line is printed at every exit.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "faults.h"
#include "gyro/text_escape.h"
#include "gyro_apps/command_line.h"
#include "gyro_apps/exit_code.h"
#include "rig.h"
#include "rotation_option.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;

void on_signal(int) { g_stop = 1; }

// The firmware an installed gyro-rig ships with (<bindir>/../share/gyro-drift),
// else the one this build made.
std::string default_firmware() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path() / GYRO_RIG_DATA_RELDIR / "gyro_drift.elf";
    if (std::filesystem::is_regular_file(installed, ec)) return installed.lexically_normal().string();
  }
#ifdef GYRO_RIG_BUILD_FIRMWARE
  return GYRO_RIG_BUILD_FIRMWARE;
#else
  return {};
#endif
}

}  // namespace

int main(int argc, char** argv) {
  gyro::rig::RigOptions opt;
  gyro::SensorConfig& s = opt.sensor;
  std::string faults_path;
  std::vector<std::string> rotations;
  std::string adapter = "ideal";

  CLI::App app{"gyro-rig: the gyro-drift firmware in simavr with a simulated MPU6050, on a pty"};
  app.add_option("--firmware", opt.firmware, "firmware ELF (default: the installed or built gyro_drift.elf)");
  app.add_option("--link", opt.link, "make PATH a symlink to the pty (replaced if it is a symlink)");
  app.add_option("--speed", opt.speed, "simulated seconds per wall second; 0 = as fast as possible")
      ->default_val(1.0)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", opt.duration_s, "stop after S simulated seconds (0 = run until signalled)")
      ->default_val(0.0)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", opt.seed, "seed of the sensor's noise")->default_val(1);
  app.add_option("--truth", opt.truth_path, "write each new sample the firmware read (CSV) to FILE");
  app.add_option("--faults", faults_path, "fault schedule: lines '<sim_s> <action> [arg]' (docs/rig.md)")
      ->check(CLI::ExistingFile);
  app.add_option(
         "--adapter", adapter,
         "USB-serial chip between the UART and the pty: ideal, ch340, ftdi or ftdi:LATENCY_MS (FT232R, "
         "latency timer 1..255 ms, 16 by default) (docs/rig.md)")
      ->capture_default_str();
  app.add_option("--control", opt.control_path, "FIFO (created if absent) taking fault commands at run time");
  auto* sensor =
      app.add_option_group("Sensor", "the MPU6050 model's physics (defaults: gyro/sensor_model.h)");
  sensor->add_option("--bias-z", s.raw_bias_dps[2], "constant Z bias, deg/s")->default_val(s.raw_bias_dps[2]);
  sensor->add_option("--noise-density", s.noise_density_dps_rthz, "white rate noise, deg/s/sqrt(Hz)")
      ->default_val(s.noise_density_dps_rthz)
      ->check(CLI::NonNegativeNumber);
  sensor->add_option("--bias-instability", s.bias_instability_dps, "Gauss-Markov bias sd, deg/s")
      ->default_val(s.bias_instability_dps)
      ->check(CLI::NonNegativeNumber);
  sensor->add_option("--bias-tau", s.bias_tau_s, "bias instability correlation time, s")
      ->default_val(s.bias_tau_s)
      ->check(CLI::PositiveNumber);
  sensor->add_option("--rate-random-walk", s.rate_random_walk_dps_rts, "rate random walk, deg/s/sqrt(s)")
      ->default_val(s.rate_random_walk_dps_rts)
      ->check(CLI::NonNegativeNumber);
  sensor->add_option("--temp-start", s.temp_start_c, "die temperature at power-on, C (warms to ambient)")
      ->default_val(s.temp_start_c);
  sensor->add_option("--temp-coeff", s.temp_coeff_dps_per_c, "bias per C away from 25.3 C, deg/s/C")
      ->default_val(s.temp_coeff_dps_per_c);
  sensor->add_option("--temp-ambient", s.temp_ambient_c, "die temperature the warm-up tends to, C")
      ->default_val(s.temp_ambient_c);
  sensor->add_option("--temp-tau", s.temp_tau_s, "warm-up time constant, s")
      ->default_val(s.temp_tau_s)
      ->check(CLI::PositiveNumber);
  sensor
      ->add_option("--accel-noise-density", s.accel_noise_density_g_rthz,
                   "accelerometer white noise, g/sqrt(Hz) (velocity random walk)")
      ->default_val(s.accel_noise_density_g_rthz)
      ->check(CLI::NonNegativeNumber);
  sensor
      ->add_option("--accel-bias-instability", s.accel_bias_instability_g,
                   "accelerometer Gauss-Markov bias sd, g (0: none)")
      ->default_val(s.accel_bias_instability_g)
      ->check(CLI::NonNegativeNumber);
  sensor
      ->add_option("--accel-bias-tau", s.accel_bias_tau_s,
                   "accelerometer bias instability correlation time, s")
      ->default_val(s.accel_bias_tau_s)
      ->check(CLI::PositiveNumber);
  sensor
      ->add_option("--accel-random-walk", s.accel_random_walk_g_rts,
                   "accelerometer bias random walk, g/sqrt(s) (0: none)")
      ->default_val(s.accel_random_walk_g_rts)
      ->check(CLI::NonNegativeNumber);
  sensor->add_option("--rotate", rotations, "START:END:RATE  rotate about Z at RATE deg/s (simulated s)");
  // The shared parse (escaped messages, --help on stdout), with the rig's
  // own code for a usage error: CLI11_PARSE would return CLI11's (105 and up).
  if (const int rc = gyro::apps::parse_command_line(app, argc, argv); rc >= 0) {
    return rc == gyro::exit_code::usage ? gyro::exit_code::rig::usage : rc;
  }

  // Usage errors after the parse: escaped, with the pointer to --help, and
  // the rig's own exit code.
  auto usage = [](const std::string& m) {
    gyro::apps::usage_error("gyro-rig", m);
    return gyro::exit_code::rig::usage;
  };
  for (const std::string& r : rotations) {
    auto seg = gyro::rig::parse_rotation(r);
    if (!seg) return usage(seg.error().message);
    s.rotation.push_back(*seg);
  }
  if (auto spec = gyro::rig::parse_adapter(adapter); spec) {
    opt.adapter = *spec;
  } else {
    return usage(spec.error().message);
  }
  if (!faults_path.empty()) {
    auto sched = gyro::rig::read_fault_schedule(faults_path);
    if (!sched) return usage(sched.error().message);
    opt.faults = std::move(*sched);
  }
  if (opt.firmware.empty()) opt.firmware = default_firmware();
  if (opt.firmware.empty()) {
    fmt::print(stderr, "gyro-rig: no firmware built into this gyro-rig; give --firmware ELF\n");
    return gyro::exit_code::rig::firmware_missing;
  }

  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::signal(SIGPIPE, SIG_IGN);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);

  auto rig = gyro::rig::Rig::create(opt);
  if (!rig) {
    fmt::print(stderr, "gyro-rig: {}\n", gyro::escape_control(rig.error().message));
    return rig.error().code == gyro::Errc::not_found || rig.error().code == gyro::Errc::io_error
               ? gyro::exit_code::rig::firmware_missing
               : gyro::exit_code::rig::usage;
  }
  gyro::rig::Rig& r = **rig;
  fmt::print("gyro-rig: firmware {}\n", opt.firmware);
  fmt::print("gyro-rig: pty {}\n", r.pty_path());
  if (!opt.link.empty()) fmt::print("gyro-rig: link {} -> {}\n", opt.link, r.pty_path());
  fmt::print("gyro-rig: adapter {}\n", gyro::rig::adapter_name(opt.adapter));
  fmt::print("gyro-rig: ready\n");

  const gyro::rig::RigEnd end = r.run(g_stop);
  int code = gyro::exit_code::rig::ok;
  switch (end) {
    case gyro::rig::RigEnd::duration:
    case gyro::rig::RigEnd::signal:
      break;
    case gyro::rig::RigEnd::firmware_done:
      fmt::print(stderr, "gyro-rig: the firmware stopped (sleep with interrupts off)\n");
      code = gyro::exit_code::rig::firmware_stopped;
      break;
    case gyro::rig::RigEnd::firmware_crashed:
      fmt::print(stderr, "gyro-rig: the firmware crashed\n");
      code = gyro::exit_code::rig::firmware_stopped;
      break;
    case gyro::rig::RigEnd::io_error:
      code = gyro::exit_code::rig::io_failure;
      break;
  }
  fmt::print("{}\n", r.stats_line());
  return code;
}
