// Tests of gyro-rig's fault command and schedule parsing (apps/gyro-rig/faults.h).
#include "faults.h"

#include <gtest/gtest.h>

using gyro::rig::FaultKind;
using gyro::rig::parse_fault_command;
using gyro::rig::parse_fault_schedule;

TEST(RigFaults, ParsesEveryCommand) {
  auto d = parse_fault_command("disconnect 2.5");
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->kind, FaultKind::disconnect);
  EXPECT_EQ(d->arg, 2.5);
  auto g = parse_fault_command("  garbage\t16 ");
  ASSERT_TRUE(g);
  EXPECT_EQ(g->kind, FaultKind::garbage);
  EXPECT_EQ(g->arg, 16.0);
  auto s = parse_fault_command("stall 0.5");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->kind, FaultKind::stall);
  auto off = parse_fault_command("i2c-off");
  ASSERT_TRUE(off);
  EXPECT_EQ(off->kind, FaultKind::i2c_off);
  EXPECT_EQ(off->arg, 0.0);
  auto off2 = parse_fault_command("i2c-off 3");
  ASSERT_TRUE(off2);
  EXPECT_EQ(off2->arg, 3.0);
  auto on = parse_fault_command("i2c-on\r");
  ASSERT_TRUE(on);
  EXPECT_EQ(on->kind, FaultKind::i2c_on);
  auto delay = parse_fault_command("delay 0.02");
  ASSERT_TRUE(delay) << delay.error().message;
  EXPECT_EQ(delay->kind, FaultKind::delay);
  EXPECT_EQ(delay->arg, 0.02);
  EXPECT_EQ(gyro::rig::fault_name(FaultKind::delay), "delay");
  auto sda = parse_fault_command("sda-low 4");
  ASSERT_TRUE(sda) << sda.error().message;
  EXPECT_EQ(sda->kind, FaultKind::sda_low);
  EXPECT_EQ(sda->arg, 4.0);
  auto sda_default = parse_fault_command("sda-low");
  ASSERT_TRUE(sda_default) << sda_default.error().message;
  EXPECT_EQ(sda_default->arg, 9.0) << "the most a recovery gives";
  EXPECT_EQ(gyro::rig::fault_name(FaultKind::sda_low), "sda-low");
  auto hang = parse_fault_command("hang");
  ASSERT_TRUE(hang) << hang.error().message;
  EXPECT_EQ(hang->kind, FaultKind::hang);
  EXPECT_EQ(gyro::rig::fault_name(FaultKind::hang), "hang");
}

TEST(RigFaults, RejectsMalformedCommands) {
  for (const char* bad :
       {"", "explode 1", "disconnect", "stall -1", "stall abc", "garbage 0", "garbage 1.5", "garbage 70000",
        "i2c-on 3", "disconnect 1 2", "stall nan", "stall inf", "delay", "delay -0.01", "delay 1 2",
        "sda-low 0", "sda-low 2.5", "sda-low 101", "sda-low 3 4", "hang 1"}) {
    auto r = parse_fault_command(bad);
    EXPECT_FALSE(r) << "'" << bad << "' was accepted";
    if (!r) {
      EXPECT_EQ(r.error().code, gyro::Errc::parse_error);
    }
  }
}

TEST(RigFaults, ScheduleIsSortedAndCommentsSkipped) {
  auto s = parse_fault_schedule("# faults\n\n5 i2c-on\n1.5 i2c-off   # sensor gone\n3 garbage 4\n", "f.txt");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->size(), 3u);
  EXPECT_EQ((*s)[0].at_s, 1.5);
  EXPECT_EQ((*s)[0].command.kind, FaultKind::i2c_off);
  EXPECT_EQ((*s)[1].at_s, 3.0);
  EXPECT_EQ((*s)[1].command.arg, 4.0);
  EXPECT_EQ((*s)[2].command.kind, FaultKind::i2c_on);
}

TEST(RigFaults, ScheduleErrorsNameFileAndLine) {
  auto s = parse_fault_schedule("1 i2c-off\nsoon stall 1\n", "f.txt");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("f.txt:2"), std::string::npos) << s.error().message;
  auto t = parse_fault_schedule("1 i2c-off\n2 stall\n", "g.txt");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("g.txt:2"), std::string::npos) << t.error().message;
}

TEST(RigFaults, AScheduleFileThatCannotBeReadIsAnErrorNotAnEmptySchedule) {
  auto r = gyro::rig::read_fault_schedule("/nonexistent/faults.txt");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::io_error);
  EXPECT_NE(r.error().message.find("/nonexistent/faults.txt: cannot read the fault schedule"),
            std::string::npos)
      << r.error().message;
}
