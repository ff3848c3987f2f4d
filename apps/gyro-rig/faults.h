// faults.h: the faults gyro-rig injects on command, for the capture's tests.
//
// A fault command is one line of text, `<action> [argument]`:
//   disconnect <s>   the pty vanishes (link removed, clients see EIO) for <s>
//                    wall seconds, then a new pty appears behind the same link;
//                    what the firmware sends meanwhile is discarded (counted)
//   garbage <n>      <n> pseudo-random bytes (seeded) join the PC-bound stream
//   stall <s>        the device freezes for <s> wall seconds: the simulation
//                    stops (its clock too), bytes from the PC wait, none come
//                    back; then it resumes where it was, nothing lost
//   i2c-off [<s>]    the MPU6050 stops answering on I2C (NACKs its address)
//                    for <s> simulated seconds, or until i2c-on
//   i2c-on           the MPU6050 answers again
//   sda-low [<n>]    the MPU6050 holds SDA low, as a sensor cut off in the
//                    middle of a byte does: no transfer can start (every one
//                    fails) until the firmware has clocked SCL <n> times
//                    (default 9, 1..100; more than 9 is a bus no recovery
//                    frees) with the TWI unit off; then it lets go
//   delay <s>        the device's next reply is late: from the next byte the
//                    firmware sends, the PC-bound stream is held back for <s>
//                    wall seconds (what it sends meanwhile waits behind it),
//                    then flows again in order, nothing lost
//   hang             the firmware hangs: its CPU is sent to avr-libc's
//                    end-of-program loop (`__stop_program: rjmp .`, with
//                    interrupts still on), as a stuck loop would; only the
//                    AVR's watchdog gets it out (a reset)
// A schedule file (--faults FILE) has one `<at_s> <action> [argument]` per
// line, at_s in simulated seconds; '#' starts a comment; blank lines are
// skipped. The control FIFO (--control PATH) takes bare commands, applied at
// once.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "gyro/result.h"

namespace gyro::rig {

/// What a fault does (see the file comment).
enum class FaultKind { disconnect, garbage, stall, i2c_off, i2c_on, delay, sda_low, hang };

/// One command: its kind and argument (seconds, or a byte count for
/// garbage; 0 when absent).
struct FaultCommand {
  FaultKind kind = FaultKind::i2c_on;
  double arg = 0.0;
};

/// A command at a simulated time.
struct ScheduledFault {
  double at_s = 0.0;  ///< simulated seconds since the rig started
  FaultCommand command;
};

/// The clocks an `sda-low` without a count needs (the most a recovery gives).
inline constexpr double kDefaultSdaLowClocks = 9.0;

/// The command's name as written in files ("i2c-off").
std::string_view fault_name(FaultKind kind) noexcept;

/// Parses `<action> [argument]`. parse_error (with the text) on an unknown
/// action, a missing or malformed argument, a negative or non-finite value,
/// a garbage count that is not a whole number in 1..65536, an sda-low clock
/// count that is not a whole number in 1..100, or extra words. sda-low
/// without a count holds for kDefaultSdaLowClocks.
Result<FaultCommand> parse_fault_command(std::string_view line);

/// Parses a schedule (see the file comment); the result is sorted by time
/// (stable). parse_error naming `source`:line on a bad line.
Result<std::vector<ScheduledFault>> parse_fault_schedule(std::string_view text, const std::string& source);

/// Reads the schedule file at `path` and parses it as parse_fault_schedule()
/// does (`path` names it in the messages). io_error naming the file when it
/// cannot be opened or read, never an empty schedule.
Result<std::vector<ScheduledFault>> read_fault_schedule(const std::string& path);

}  // namespace gyro::rig
