// Tests of gyro/allan_option_names.h: the tau spacing and noise type words
// of the programs and the Python module.
#include <gtest/gtest.h>

#include <string>

#include "gyro/allan_option_names.h"

namespace {

using gyro::AllanOptions;
using gyro::PowerLawNoise;
using gyro::TauSpacing;

TEST(AllanOptionNames, EveryNoiseTypeReadsBackFromItsName) {
  for (const PowerLawNoise n :
       {PowerLawNoise::white_phase, PowerLawNoise::flicker_phase, PowerLawNoise::white_rate,
        PowerLawNoise::flicker_rate, PowerLawNoise::random_walk_rate}) {
    const auto back = gyro::parse_power_law_noise(gyro::power_law_noise_name(n));
    ASSERT_TRUE(back.has_value()) << gyro::power_law_noise_name(n);
    EXPECT_EQ(*back, n);
  }
  EXPECT_EQ(gyro::power_law_noise_name(PowerLawNoise::white_rate), "white_rate");
  EXPECT_EQ(gyro::power_law_noise_name(static_cast<PowerLawNoise>(7)), "unknown");
  EXPECT_FALSE(gyro::parse_power_law_noise("White_rate").has_value());
  EXPECT_FALSE(gyro::parse_power_law_noise("pink").has_value());
  EXPECT_FALSE(gyro::parse_power_law_noise("unknown").has_value());
  EXPECT_FALSE(gyro::parse_power_law_noise("").has_value());
  EXPECT_EQ(gyro::power_law_noise_choices(),
            "white_phase, flicker_phase, white_rate, flicker_rate or random_walk_rate");
}

TEST(AllanOptionNames, TauSpacingsSetTheOptions) {
  AllanOptions opt;
  ASSERT_TRUE(gyro::set_tau_spacing("octave", opt));
  EXPECT_EQ(opt.spacing, TauSpacing::octave);
  ASSERT_TRUE(gyro::set_tau_spacing("all", opt));
  EXPECT_EQ(opt.spacing, TauSpacing::all);
  ASSERT_TRUE(gyro::set_tau_spacing("decade7", opt));
  EXPECT_EQ(opt.spacing, TauSpacing::per_decade);
  EXPECT_EQ(opt.per_decade, 7);
  ASSERT_TRUE(gyro::set_tau_spacing("decade1000", opt));
  EXPECT_EQ(opt.per_decade, 1000);
}

TEST(AllanOptionNames, ABadSpacingIsAnErrorQuotingItAndLeavesTheOptions) {
  for (const std::string bad :
       {"decade0", "decade1001", "decade", "decade2.5", "decade-3", "decade20x", "weekly", "Octave", ""}) {
    AllanOptions opt;
    opt.spacing = TauSpacing::octave;
    const auto r = gyro::set_tau_spacing(bad, opt);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().code, gyro::Errc::invalid_argument);
    EXPECT_NE(r.error().message.find("'" + bad + "'"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("decade"), std::string::npos) << r.error().message;
    EXPECT_EQ(opt.spacing, TauSpacing::octave) << bad;
  }
  AllanOptions opt;
  EXPECT_NE(gyro::set_tau_spacing("weekly", opt).error().message.find("decade20, decadeK, octave or all"),
            std::string::npos);
  EXPECT_NE(gyro::set_tau_spacing("decade0", opt).error().message.find("1..1000"), std::string::npos);
}

}  // namespace
