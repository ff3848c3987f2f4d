// test_usb_adapter.cpp: the capture's adapter report
// (apps/gyro-capture/src/usb_adapter.h) on fake sysfs trees laid out as the
// kernel does (class/tty/<tty>/device a symlink into devices/, the USB
// device's idVendor/idProduct some levels up, ftdi_sio's latency_timer on
// the port), and the low-latency request on a pty.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "usb_adapter.h"

namespace gyro::capture {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

class FakeSysfs : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            fmt_name(::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "class" / "tty");
  }
  void TearDown() override { fs::remove_all(root_); }

  static std::string fmt_name(const char* test) { return std::string("gyro_usb_adapter_") + test + "_" +
                                                         std::to_string(::getpid()); }

  static void write(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text << "\n";
  }

  // A USB serial port: devices/usb1/1-1 (the USB device) / 1-1:1.0 (the
  // interface) [/ <tty> (usb-serial port)], linked from class/tty/<tty>/device.
  fs::path add_usb_tty(const std::string& tty, const std::string& vid, const std::string& pid,
                       const std::string& driver, bool port_level) {
    const fs::path usb = root_ / "devices" / "pci0000:00" / "usb1" / ("1-" + tty);
    write(usb / "idVendor", vid);
    write(usb / "idProduct", pid);
    fs::path dev = usb / ("1-" + tty + ":1.0");
    if (port_level) dev /= tty;
    fs::create_directories(dev);
    const fs::path drv = root_ / "bus" / "usb" / "drivers" / driver;
    fs::create_directories(drv);
    fs::create_directory_symlink(drv, dev / "driver");
    fs::create_directories(root_ / "class" / "tty" / tty);
    fs::create_directory_symlink(dev, root_ / "class" / "tty" / tty / "device");
    return dev;
  }

  fs::path root_;
};

TEST_F(FakeSysfs, Ft232rAtTheDefault16MsCannotBeLoweredAndSaysWhatToDo) {
  const fs::path port = add_usb_tty("ttyUSB0", "0403", "6001", "ftdi_sio", true);
  write(port / "latency_timer", "16");
  const UsbAdapter a = probe_usb_adapter("/dev/ttyUSB0", root_.string(), false);
  EXPECT_EQ(a.tty, "ttyUSB0");
  EXPECT_EQ(a.chip, "FT232R");
  EXPECT_EQ(a.vendor, 0x0403);
  EXPECT_EQ(a.product, 0x6001);
  EXPECT_EQ(a.driver, "ftdi_sio");
  EXPECT_EQ(a.latency_timer_ms, 16);
  EXPECT_FALSE(a.low_latency);
  EXPECT_NE(describe(a).find("FT232R (0403:6001, ftdi_sio), latency timer 16 ms, low latency not available"),
            std::string::npos)
      << describe(a);
  EXPECT_EQ(brief(a), "FT232R 16 ms");
  const auto m = adapter_metadata(a);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0], (std::pair<std::string, std::string>{"adapter", "FT232R"}));
  EXPECT_EQ(m[1], (std::pair<std::string, std::string>{"usb_id", "0403:6001"}));
  EXPECT_EQ(m[2], (std::pair<std::string, std::string>{"latency_timer_ms", "16"}));

  // The paper's protocol: a 10 ms window in a 15 ms interval.
  const auto problem = latency_problem(a, milliseconds(10), milliseconds(15));
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("16 ms, longer than the 10 ms reply window"), std::string::npos) << *problem;
  EXPECT_NE(problem->find("did not take low latency"), std::string::npos) << *problem;
  EXPECT_NE(problem->find("ATTR{device/latency_timer}=\"1\""), std::string::npos) << *problem;
  EXPECT_NE(problem->find("ATTRS{idVendor}==\"0403\", ATTRS{idProduct}==\"6001\""), std::string::npos) << *problem;
  EXPECT_NE(problem->find("echo 1 > " + (root_ / "class/tty/ttyUSB0/device/latency_timer").string()),
            std::string::npos)
      << *problem;
  // A 17 ms window does not fit a 15 ms slot: the message says what it would take.
  EXPECT_NE(problem->find("--interval-ms 19 --reply-timeout-ms 17"), std::string::npos) << *problem;

  // With a longer interval the wider window fits, and its cost is named.
  const auto wide = latency_problem(a, milliseconds(10), milliseconds(30));
  ASSERT_TRUE(wide.has_value());
  EXPECT_NE(wide->find("--reply-timeout-ms 17: that costs"), std::string::npos) << *wide;
  // A window that covers the timer is fine.
  EXPECT_FALSE(latency_problem(a, milliseconds(17), milliseconds(30)).has_value());
}

TEST_F(FakeSysfs, Ft232rLoweredTo1MsFitsTheWindow) {
  const fs::path port = add_usb_tty("ttyUSB1", "0403", "6001", "ftdi_sio", true);
  write(port / "latency_timer", "1");
  const UsbAdapter a = probe_usb_adapter("/dev/ttyUSB1", root_.string(), true);
  EXPECT_EQ(a.latency_timer_ms, 1);
  EXPECT_TRUE(a.low_latency);
  EXPECT_NE(describe(a).find("latency timer 1 ms, low latency set"), std::string::npos) << describe(a);
  EXPECT_FALSE(latency_problem(a, milliseconds(10), milliseconds(15)).has_value());
  // Even a 2 ms window holds a 1 ms timer plus a USB frame.
  EXPECT_FALSE(latency_problem(a, milliseconds(2), milliseconds(15)).has_value());
}

TEST_F(FakeSysfs, Ch340HasNoLatencyTimer) {
  add_usb_tty("ttyUSB0", "1a86", "7523", "ch341", true);
  const UsbAdapter a = probe_usb_adapter("/dev/ttyUSB0", root_.string(), false);
  EXPECT_EQ(a.chip, "CH340");
  EXPECT_EQ(a.driver, "ch341");
  EXPECT_FALSE(a.latency_timer_ms.has_value());
  EXPECT_NE(describe(a).find("CH340 (1a86:7523, ch341), no latency timer"), std::string::npos) << describe(a);
  EXPECT_FALSE(latency_problem(a, milliseconds(10), milliseconds(15)).has_value());
  EXPECT_EQ(adapter_metadata(a).size(), 2u);
  EXPECT_EQ(brief(a), "CH340");
}

TEST_F(FakeSysfs, Cp210xAndNativeCdcAcm) {
  add_usb_tty("ttyUSB2", "10c4", "ea60", "cp210x", true);
  EXPECT_EQ(probe_usb_adapter("/dev/ttyUSB2", root_.string(), false).chip, "CP210x");
  // cdc_acm: class/tty/ttyACM0/device is the interface itself.
  add_usb_tty("ttyACM0", "2341", "8036", "cdc_acm", false);
  const UsbAdapter acm = probe_usb_adapter("/dev/ttyACM0", root_.string(), false);
  EXPECT_EQ(acm.chip, "USB CDC ACM");
  EXPECT_EQ(acm.vendor, 0x2341);
  // An unknown chip under a known driver is named by the driver.
  add_usb_tty("ttyUSB3", "0403", "7777", "ftdi_sio", true);
  EXPECT_EQ(probe_usb_adapter("/dev/ttyUSB3", root_.string(), false).chip, "FTDI");
}

TEST_F(FakeSysfs, NoSysfsEntryIsNoUsbAdapter) {
  const UsbAdapter a = probe_usb_adapter("/dev/pts/5", root_.string(), false);
  EXPECT_EQ(a.tty, "5");
  EXPECT_TRUE(a.chip.empty());
  EXPECT_FALSE(a.latency_timer_ms.has_value());
  EXPECT_NE(describe(a).find("no USB adapter"), std::string::npos);
  EXPECT_EQ(brief(a), "");
  EXPECT_EQ(adapter_metadata(a), (std::vector<std::pair<std::string, std::string>>{{"adapter", "none"}}));
  EXPECT_FALSE(latency_problem(a, milliseconds(1), milliseconds(15)).has_value());
}

TEST_F(FakeSysfs, UnreadableLatencyTimerIsUnknown) {
  const fs::path port = add_usb_tty("ttyUSB0", "0403", "6001", "ftdi_sio", true);
  write(port / "latency_timer", "garbage");
  EXPECT_FALSE(probe_usb_adapter("/dev/ttyUSB0", root_.string(), false).latency_timer_ms.has_value());
}

TEST(UsbAdapter, LowLatencyOnAPtyIsRefusedHarmlessly) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const int slave = ::open(::ptsname(master), O_RDWR | O_NOCTTY);
  ASSERT_GE(slave, 0);
  EXPECT_FALSE(request_low_latency(slave));
  // The tty still works.
  ASSERT_EQ(::write(master, "x", 1), 1);
  ::close(slave);
  ::close(master);
  EXPECT_FALSE(request_low_latency(-1));
}

TEST(UsbAdapter, SysfsRootComesFromTheEnvironment) {
  ::unsetenv("GYRO_CAPTURE_SYSFS_ROOT");
  EXPECT_EQ(sysfs_root(), "/sys");
  ::setenv("GYRO_CAPTURE_SYSFS_ROOT", "/tmp/fake", 1);
  EXPECT_EQ(sysfs_root(), "/tmp/fake");
  ::setenv("GYRO_CAPTURE_SYSFS_ROOT", "", 1);
  EXPECT_EQ(sysfs_root(), "/sys");
  ::unsetenv("GYRO_CAPTURE_SYSFS_ROOT");
}

TEST(UsbAdapter, LateRepliesHintWhenTheLinkHoldsReplies) {
  UsbAdapter pty;
  pty.tty = "5";
  // A healthy campaign, and one with a few late replies of a busy machine.
  EXPECT_FALSE(late_replies_hint(pty, {4000, 0, 0, 0}).has_value());
  EXPECT_FALSE(late_replies_hint(pty, {441, 241, 12, 0}).has_value());
  EXPECT_FALSE(late_replies_hint(pty, {10, 5, 5, 0}).has_value());  // too few requests to tell
  // A tenth of the requests answered late (an FTDI at 16 ms, paper frame).
  const auto paper = late_replies_hint(pty, {148, 48, 24, 0});
  ASSERT_TRUE(paper.has_value());
  EXPECT_NE(paper->find("48 of 148 requests timed out, 24 replies arrived late"), std::string::npos) << *paper;
  EXPECT_NE(paper->find("ATTR{device/latency_timer}=\"1\""), std::string::npos) << *paper;
  EXPECT_NE(paper->find("5: no USB adapter known to sysfs"), std::string::npos) << *paper;
  // Paper frame on the rig's ftdi:16: few late frames decoded, most flushed
  // between windows (300 bytes: 100 frames).
  EXPECT_TRUE(late_replies_hint(pty, {324, 124, 20, 0, 300}).has_value());
  EXPECT_FALSE(late_replies_hint(pty, {441, 241, 12, 0, 9}).has_value());
  // Runs cut out of step (the extended frame's seq saw the replies stay behind).
  const auto ext = late_replies_hint(pty, {406, 340, 190, 4});
  ASSERT_TRUE(ext.has_value());
  EXPECT_NE(ext->find("4 runs cut because the replies stayed behind"), std::string::npos) << *ext;
}

}  // namespace
}  // namespace gyro::capture
