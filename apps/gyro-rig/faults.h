// faults.h: the faults gyro-rig injects on command, for the capture's tests:
// the parser of a command (`<action> [argument]`, from the control FIFO) and
// of a schedule (--faults FILE). What each fault does: docs/rig.md, "Faults".
//
//   auto c = gyro::rig::parse_fault_command("stall 0.5");   // {stall, 0.5}
//   auto s = gyro::rig::read_fault_schedule("faults.txt");  // sorted by time
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "gyro/result.h"

namespace gyro::rig {

/// Which fault a command asks for (what each does: docs/rig.md, "Faults").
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

/// Parses a schedule: one `<at_s> <action> [argument]` a line, at_s in
/// simulated seconds; '#' starts a comment, blank lines are skipped. The
/// result is sorted by time (stable). parse_error naming `source`:line on a
/// bad line.
Result<std::vector<ScheduledFault>> parse_fault_schedule(std::string_view text, const std::string& source);

/// Reads the schedule file at `path` and parses it as parse_fault_schedule()
/// does (`path` names it in the messages). io_error naming the file when it
/// cannot be opened or read, never an empty schedule.
Result<std::vector<ScheduledFault>> read_fault_schedule(const std::string& path);

}  // namespace gyro::rig
