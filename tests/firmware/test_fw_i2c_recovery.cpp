// Tests of fw_i2c_recovery.h: the bus-clear sequence on simulated lines
// that record every edge, with a device that holds SDA low for a given
// number of SCL clocks.
#include <gtest/gtest.h>

#include <string>

#include "fw_i2c_recovery.h"

namespace gyro::fw {
namespace {

// Open-drain lines; the device holds SDA for `hold` rising SCL edges (or,
// with scl_stuck, holds SCL low for ever). `trace` records the master's
// actions: 'c'/'C' SCL driven low / released, 'd'/'D' SDA, '.' a half period.
class TraceLines : public I2cLines {
 public:
  explicit TraceLines(unsigned hold, bool scl_stuck = false) : hold_(hold), scl_stuck_(scl_stuck) {}
  void pull_scl_low(bool low) override {
    if (!low && scl_low_) {
      ++rising;
      if (hold_ > 0) --hold_;
    }
    scl_low_ = low;
    trace += low ? 'c' : 'C';
  }
  void pull_sda_low(bool low) override {
    if (low != sda_low_ && !scl_low_ && scl_high()) {
      if (low) {
        ++starts;
      } else {
        ++stops;
      }
    }
    sda_low_ = low;
    trace += low ? 'd' : 'D';
  }
  bool scl_high() override { return !scl_low_ && !scl_stuck_; }
  bool sda_high() override { return !sda_low_ && hold_ == 0; }
  void half_period() override { trace += '.'; }

  std::string trace;
  unsigned rising = 0, starts = 0, stops = 0;

 private:
  unsigned hold_;
  bool scl_stuck_;
  bool scl_low_ = true;  // as a disabled TWI unit may leave them
  bool sda_low_ = true;
};

TEST(FwI2cRecovery, AnIdleBusIsLeftAlone) {
  TraceLines lines(0);
  const I2cRecovery r = recover_i2c_bus(lines);
  EXPECT_EQ(r.status, kI2cBusIdle);
  EXPECT_EQ(r.clocks, 0);
  EXPECT_EQ(lines.rising, 1u) << "only the release";
  EXPECT_EQ(lines.trace, "DC.");
}

TEST(FwI2cRecovery, ClocksUntilSdaIsReleasedThenStops) {
  for (unsigned hold = 1; hold <= kI2cRecoveryMaxClocks; ++hold) {
    SCOPED_TRACE(hold);
    TraceLines lines(hold + 1);  // the release of SCL is the first rising edge
    const I2cRecovery r = recover_i2c_bus(lines);
    EXPECT_EQ(r.status, kI2cBusFreed);
    EXPECT_EQ(r.clocks, hold);
    EXPECT_EQ(lines.starts, 0u) << "SDA never falls while SCL is high";
    EXPECT_EQ(lines.stops, 1u) << "one STOP at the end";
    EXPECT_EQ(lines.trace.substr(lines.trace.size() - 8), "c.d.C.D.") << lines.trace;
    EXPECT_TRUE(lines.sda_high());
    EXPECT_TRUE(lines.scl_high());
  }
}

TEST(FwI2cRecovery, GivesUpAfterNineClocks) {
  TraceLines lines(100);
  const I2cRecovery r = recover_i2c_bus(lines);
  EXPECT_EQ(r.status, kI2cBusStuck);
  EXPECT_EQ(r.clocks, kI2cRecoveryMaxClocks);
  EXPECT_EQ(lines.stops, 0u);
}

TEST(FwI2cRecovery, SclHeldLowIsStuck) {
  TraceLines lines(0, true);
  const I2cRecovery r = recover_i2c_bus(lines);
  EXPECT_EQ(r.status, kI2cBusStuck);
  EXPECT_EQ(r.clocks, 0);
}

}  // namespace
}  // namespace gyro::fw
