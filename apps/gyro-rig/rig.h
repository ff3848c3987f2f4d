// rig.h: the virtual rig -- the real firmware ELF running in simavr
// (ATmega328P at 16 MHz), the shared MPU6050 model (gyro/mpu6050.h) on its
// TWI bus at 0x68, and UART0 bridged to a pseudo-terminal by our own bridge,
// through a USB adapter model (usb_adapter_model.h) and with faults
// (faults.h). How the pieces meet (TWI, the UART both ways, time, baud, the
// held SDA): docs/rig.md, "How it works", "USB adapters" and "Faults".
//
//   auto rig = gyro::rig::Rig::create(options);   // Result<unique_ptr<Rig>>
//   fmt::print("gyro-rig: pty {}\n", (*rig)->pty_path());
//   gyro::rig::RigEnd end = (*rig)->run(g_stop);   // until duration, signal, end
//   fmt::print("{}\n", (*rig)->stats_line());
#pragma once

#include <simavr/avr_ioport.h>
#include <simavr/avr_twi.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_irq.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "faults.h"
#include "gyro/mpu6050.h"
#include "gyro/result.h"
#include "lag_meter.h"
#include "pty.h"
#include "usb_adapter_model.h"

namespace gyro::rig {

/// Everything the rig is told on its command line.
struct RigOptions {
  std::string firmware;                ///< the ELF to run
  std::string link;                    ///< symlink to the pty ("" for none)
  double speed = 1.0;                  ///< simulated / wall time; 0 = unpaced
  double duration_s = 0.0;             ///< stop after this simulated time; 0 = never
  std::uint64_t seed = 1;              ///< the sensor's (and garbage's) seed
  std::string truth_path;              ///< truth CSV ("" for none)
  std::vector<ScheduledFault> faults;  ///< the fault schedule
  std::string control_path;            ///< control FIFO ("" for none)
  SensorConfig sensor;                 ///< the sensor's physics
  AdapterSpec adapter;                 ///< the USB-serial chip between UART and pty
};

/// Counters for the stats line.
struct RigStats {
  double sim_s = 0.0;                    ///< simulated seconds run
  double wall_s = 0.0;                   ///< wall seconds since start
  std::uint64_t pc_to_dev = 0;           ///< bytes handed to the AVR's receiver
  std::uint64_t dev_to_pc = 0;           ///< bytes written to the pty (garbage included)
  std::uint64_t dropped = 0;             ///< bytes lost without a fault asking for it
  std::uint64_t discarded_by_fault = 0;  ///< bytes lost to a disconnect
  std::uint64_t garbage = 0;             ///< garbage bytes injected
  std::uint64_t pending_to_dev = 0;      ///< bytes from the PC not yet delivered at exit
  std::uint64_t pending_to_pc = 0;       ///< bytes from the AVR not yet written at exit
  std::uint64_t i2c_transactions = 0;    ///< MPU6050 transactions ACKed
  std::uint64_t i2c_nacked = 0;          ///< MPU6050 transactions NACKed (fault)
  std::uint64_t i2c_sda_held = 0;        ///< STARTs refused while the sensor held SDA low
  std::uint64_t scl_clocks = 0;          ///< SCL clocks the firmware gave by hand (bus recovery)
  std::uint64_t baud_garbled = 0;        ///< bytes garbled because the PC's and the UART's bauds differed
  /// Paced (--speed > 0): the most the simulated clock fell behind the wall
  /// clock (a loaded machine), s.
  double max_lag_s = 0.0;
  /// Paced: the most that lag grew within LagMeter::kWindowS (15 ms) of wall
  /// time, s:
  /// over such a stretch the device's clock moved at most this much less
  /// than the PC's.
  double max_lag_rise_s = 0.0;
};

/// Why run() returned.
enum class RigEnd { duration, signal, firmware_done, firmware_crashed, io_error };

/// The rig. Only one per process (simavr's IRQ callbacks carry a pointer
/// to it). Not copyable.
class Rig {
 public:
  /// Loads the firmware, builds the AVR and the sensor, opens the pty (and
  /// link, control FIFO, truth file). io_error / invalid_argument with a
  /// message on failure.
  static Result<std::unique_ptr<Rig>> create(RigOptions options);
  ~Rig();
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  /// The pty's slave path.
  [[nodiscard]] const std::string& pty_path() const noexcept { return pty_.slave_path(); }

  /// Runs until the duration, `stop` becoming non-zero, or the firmware's
  /// end. Messages (faults applied, reconnects) go to stdout.
  RigEnd run(const volatile std::sig_atomic_t& stop);

  /// The counters now.
  [[nodiscard]] RigStats stats() const;
  /// One line: "gyro-rig: stats sim_s=... wall_s=... speed=... ...".
  [[nodiscard]] std::string stats_line() const;

 private:
  explicit Rig(RigOptions options);

  static void on_twi(avr_irq_t* irq, std::uint32_t value, void* param);
  static void on_portc_ddr(avr_irq_t* irq, std::uint32_t value, void* param);
  static void on_uart_out(avr_irq_t* irq, std::uint32_t value, void* param);
  static void on_uart_xon(avr_irq_t* irq, std::uint32_t value, void* param);
  static void on_uart_xoff(avr_irq_t* irq, std::uint32_t value, void* param);

  [[nodiscard]] std::uint64_t sim_ns() const noexcept;
  [[nodiscard]] double wall_s() const noexcept;
  [[nodiscard]] std::int64_t wall_ns() const noexcept;
  void pull_adapter();
  [[nodiscard]] bool adapter_due() const noexcept;
  void feed_uart();
  bool service_io(double timeout_s);
  void apply(const FaultCommand& c);
  void read_control();
  void write_truth();
  void set_sda_external(bool high);
  void update_uart_baud();
  void update_pc_baud();
  [[nodiscard]] bool bauds_match() const noexcept;

  RigOptions opt_;
  avr_t* avr_ = nullptr;
  avr_uart_t* uart_ = nullptr;
  avr_irq_t* uart_in_ = nullptr;
  avr_irq_t* twi_irq_ = nullptr;
  Mpu6050 mpu_;
  bool twi_selected_ = false;
  unsigned sda_hold_clocks_ = 0;  // sda-low: rising SCL edges until SDA is let go (0: not held)
  unsigned sda_clocks_seen_ = 0;  // clocks given during the current hold
  std::uint8_t portc_ddr_ = 0;    // DDRC as last written
  avr_flashaddr_t stop_pc_ = 0;   // avr-libc's __stop_program loop (the hang fault; 0: none)
  bool uart_xoff_ = false;
  std::uint32_t uart_baud_ = 0;     // the AVR's UART speed (UBRR0, U2X0); 0 until enabled
  std::uint32_t pc_baud_ = 115200;  // the pty's speed as the client set it (0: unknown)

  Pty pty_;
  UsbAdapterModel adapter_;           // holds bytes between the UART and the pty (--adapter)
  std::string to_pc_;                 // queued for the pty
  std::vector<std::uint8_t> to_dev_;  // queued for the AVR
  std::size_t to_dev_head_ = 0;

  std::FILE* truth_ = nullptr;
  std::uint64_t truth_last_index_ = 0;

  int control_fd_ = -1;
  int control_keepalive_fd_ = -1;
  bool control_created_ = false;
  std::string control_buf_;

  std::size_t next_fault_ = 0;
  Rng garbage_rng_;
  Rng garble_rng_;  // bytes the PC receives at a wrong speed
  using Clock = std::chrono::steady_clock;
  Clock::time_point wall_start_;
  double paused_s_ = 0.0;           // wall time spent stalled (pacing shift)
  LagMeter lag_;                    // RigStats::max_lag_s, max_lag_rise_s
  double stall_start_s_ = 0.0;      // wall time the current stall began
  double stall_until_s_ = -1.0;     // wall time a stall ends (< 0: none)
  double reconnect_at_s_ = -1.0;    // wall time the pty returns (< 0: connected)
  double delay_armed_s_ = -1.0;     // a `delay` waiting for the firmware's next byte (< 0: none)
  double hold_until_s_ = -1.0;      // wall time the held PC-bound bytes go out (< 0: not held)
  std::uint64_t i2c_on_at_ns_ = 0;  // simulated time the sensor answers again (0: none)

  RigStats st_;
};

}  // namespace gyro::rig
