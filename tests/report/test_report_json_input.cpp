// gyro-report's JSON input (apps/gyro-report/json_input.h) and the noise-term
// reader built on it: the doubles gyro-report writes (json_number) read back
// bit for bit, and a missing or mistyped key is an error naming it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "json_input.h"
#include "json_output.h"

namespace {

using gyro::report::json_number;
using gyro::report::json_number_at;
using gyro::report::read_allan_json_terms;
using gyro::report::read_json_file;

/// The values shortest round-trip printing most often gets wrong: no short
/// decimal, the extremes of the exponent range, subnormals, integers past 2^53.
std::vector<double> awkward_values() {
  return {0.1,
          0.3,
          1.0 / 3.0,
          2.0 / 3.0,
          M_PI,
          5e-324,                   // the smallest subnormal
          2.225073858507201e-308,   // the largest subnormal
          2.2250738585072014e-308,  // the smallest normal
          1.7976931348623157e308,   // the largest double
          9007199254740994.0,       // 2^53 + 2: printed as an integer
          1e15,
          1e16,
          123456789012345680.0,
          1e-5,
          0.000123,
          4.35,
          5e-7,
          std::nextafter(1.0, 2.0),
          std::nextafter(1.0, 0.0)};
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

/// json_number's text as a JSON document's value, read back by json_number_at.
double read_back(double v) {
  const nlohmann::json doc = nlohmann::json::parse("{\"v\": " + json_number(v) + "}");
  auto r = json_number_at(doc, "/v", "test");
  EXPECT_TRUE(r.ok()) << json_number(v) << ": " << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : std::nan("");
}

TEST(ReportJsonInput, AwkwardDoublesReadBackBitForBit) {
  for (double v : awkward_values()) {
    for (double s : {v, -v}) {
      EXPECT_EQ(bits(read_back(s)), bits(s)) << json_number(s) << " read back as " << read_back(s);
    }
  }
}

TEST(ReportJsonInput, RandomDoublesReadBackBitForBit) {
  // Every exponent and mantissa pattern: random bits, the finite ones.
  std::mt19937_64 rng(20261217);
  int checked = 0;
  while (checked < 20000) {
    const double v = std::bit_cast<double>(rng());
    if (!std::isfinite(v) || v == 0.0) continue;
    ASSERT_EQ(bits(read_back(v)), bits(v)) << json_number(v);
    ++checked;
  }
}

TEST(ReportJsonInput, NegativeZeroKeepsItsSign) {
  // fmt's shortest form of -0.0 is "-0", which JSON readers (nlohmann's and
  // Python's alike) take as the integer 0: json_number writes "-0.0".
  EXPECT_EQ(json_number(-0.0), "-0.0");
  EXPECT_EQ(json_number(0.0), "0");
  EXPECT_TRUE(std::signbit(read_back(-0.0)));
}

TEST(ReportJsonInput, NonFiniteIsWrittenNullAndRefusedOnRead) {
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  const nlohmann::json doc = nlohmann::json::parse(R"({"v": null})");
  auto r = json_number_at(doc, "/v", "f.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "f.json: /v: is null, not a number");
}

TEST(ReportJsonInput, MissingAndMistypedKeysAreNamed) {
  const nlohmann::json doc = nlohmann::json::parse(R"({"a": {"b": "1.5", "c": [1]}})");
  auto missing = json_number_at(doc, "/a/x", "f.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, gyro::Errc::parse_error);
  EXPECT_EQ(missing.error().message, "f.json: /a/x: missing");
  auto text = json_number_at(doc, "/a/b", "f.json");
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.error().message, "f.json: /a/b: is a JSON string (\"1.5\"), not a number");
  auto through_array = json_number_at(doc, "/a/c/z", "f.json");
  ASSERT_FALSE(through_array.ok());
  EXPECT_NE(through_array.error().message.find("f.json: /a/c/z"), std::string::npos);
  auto not_object = gyro::report::json_require_object(doc, "/a/c", "f.json");
  ASSERT_FALSE(not_object.ok());
  EXPECT_EQ(not_object.error().message, "f.json: /a/c: is a JSON array, not an object");
}

class ReportJsonFile : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("gyro_report_json_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(ReportJsonFile, NoiseTermsWrittenByJsonNumberReadBackBitForBit) {
  const double q = 5e-324, n = 1.0 / 3.0, b = 0.1, k = 1.7976931348623157e308, r = 2.225073858507201e-308;
  const auto p = write("allan.json", "{\"noise_terms\": {\"quantization_deg\": " + json_number(q) +
                                         ", \"angle_random_walk_dps_per_sqrt_hz\": " + json_number(n) +
                                         ", \"bias_instability_dps\": " + json_number(b) +
                                         ", \"rate_random_walk_dps_per_sqrt_s\": " + json_number(k) +
                                         ", \"rate_ramp_dps2\": " + json_number(r) + "}}\n");
  auto t = read_allan_json_terms(p);
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(bits(t->quantization_deg), bits(q));
  EXPECT_EQ(bits(t->angle_random_walk_dps_rthz), bits(n));
  EXPECT_EQ(bits(t->bias_instability_dps), bits(b));
  EXPECT_EQ(bits(t->rate_random_walk_dps_rts), bits(k));
  EXPECT_EQ(bits(t->rate_ramp_dps2), bits(r));
}

TEST_F(ReportJsonFile, MissingNoiseTermIsAnErrorNamingFileAndKey) {
  const auto p = write("partial.json", R"({"noise_terms": {"quantization_deg": 0,
    "angle_random_walk_dps_per_sqrt_hz": 0.01, "rate_random_walk_dps_per_sqrt_s": 2e-4, "rate_ramp_dps2": 0}})");
  auto t = read_allan_json_terms(p);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().code, gyro::Errc::parse_error);
  EXPECT_NE(t.error().message.find(p.generic_string() + ": /noise_terms/bias_instability_dps: missing"),
            std::string::npos)
      << t.error().message;
}

TEST_F(ReportJsonFile, NumberBeyondADoubleIsAParseErrorNamingTheFile) {
  // nlohmann refuses 1e999 with an out_of_range exception, not a parse
  // error: it must still come back as an error that names the file.
  const auto p = write("huge.json", R"({"noise_terms": {"angle_random_walk_dps_per_sqrt_hz": 1e999}})");
  auto t = read_json_file(p);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().code, gyro::Errc::parse_error);
  EXPECT_NE(t.error().message.find(p.generic_string() + ": not valid JSON"), std::string::npos)
      << t.error().message;
  EXPECT_NE(t.error().message.find("1e999"), std::string::npos) << t.error().message;
}

/// An allan --json "noise_terms" object: the five terms, then `extra` (", KEY: VALUE" pairs).
std::string allan_terms_json(const std::string& extra) {
  return R"({"noise_terms": {"quantization_deg": 0, "angle_random_walk_dps_per_sqrt_hz": 0.005,
    "bias_instability_dps": 0.001, "rate_random_walk_dps_per_sqrt_s": 5e-5, "rate_ramp_dps2": 0)" +
         extra + "}}\n";
}

TEST_F(ReportJsonFile, GaussMarkovBiasIsReadExactlyAndIsNoneWithoutItsKeys) {
  // A fitted bias enters the terms bit for bit; a file from before allan
  // fitted it (neither key) means no such bias, as does sd 0.
  const double sd = 1.0 / 3.0, tau = 0.1;
  auto t = read_allan_json_terms(
      write("gm.json", allan_terms_json(", \"gauss_markov_sd_dps\": " + json_number(sd) +
                                        ", \"gauss_markov_tau_s\": " + json_number(tau))));
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(bits(t->gauss_markov.sd_dps), bits(sd));
  EXPECT_EQ(bits(t->gauss_markov.tau_s), bits(tau));
  EXPECT_EQ(t->bias_instability_dps, 0.001);
  auto old = read_allan_json_terms(write("old.json", allan_terms_json("")));
  ASSERT_TRUE(old.ok()) << old.error().message;
  EXPECT_EQ(old->gauss_markov.sd_dps, 0.0);
  EXPECT_EQ(old->gauss_markov.tau_s, 0.0);
  EXPECT_EQ(old->angle_random_walk_dps_rthz, 0.005);
  auto zero = read_allan_json_terms(
      write("zero.json", allan_terms_json(R"(, "gauss_markov_sd_dps": 0, "gauss_markov_tau_s": 0)")));
  ASSERT_TRUE(zero.ok()) << zero.error().message;
  EXPECT_EQ(zero->gauss_markov.sd_dps, 0.0);
}

TEST_F(ReportJsonFile, BadGaussMarkovKeyIsAnErrorNamingFileAndKey) {
  struct Case {
    const char* extra;
    const char* key;
    const char* why;
  };
  const Case cases[] = {
      {R"(, "gauss_markov_sd_dps": -0.004, "gauss_markov_tau_s": 30)", "gauss_markov_sd_dps", "non-negative"},
      {R"(, "gauss_markov_sd_dps": 0.004, "gauss_markov_tau_s": -30)", "gauss_markov_tau_s", "non-negative"},
      {R"(, "gauss_markov_sd_dps": null, "gauss_markov_tau_s": 30)", "gauss_markov_sd_dps", "null"},
      {R"(, "gauss_markov_sd_dps": 0.004, "gauss_markov_tau_s": "30")", "gauss_markov_tau_s", "not a number"},
      {R"(, "gauss_markov_sd_dps": 0.004, "gauss_markov_tau_s": 0)", "gauss_markov_tau_s",
       "correlation time"},
      {R"(, "gauss_markov_sd_dps": 0.004)", "gauss_markov_tau_s", "missing"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const auto p = write("bad" + std::to_string(i++) + ".json", allan_terms_json(c.extra));
    auto t = read_allan_json_terms(p);
    ASSERT_FALSE(t.ok()) << c.extra;
    EXPECT_EQ(t.error().code, gyro::Errc::parse_error) << c.extra;
    const std::string& m = t.error().message;
    EXPECT_NE(m.find(p.generic_string() + ": /noise_terms/" + c.key), std::string::npos) << m;
    EXPECT_NE(m.find(c.why), std::string::npos) << m;
  }
}

TEST_F(ReportJsonFile, InvalidJsonAndUnreadableFileAreNamed) {
  const auto bad = write("bad.json", "{\"noise_terms\": {\"quantization_deg\": 0,");
  auto t = read_json_file(bad);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().code, gyro::Errc::parse_error);
  EXPECT_NE(t.error().message.find(bad.generic_string() + ": not valid JSON"), std::string::npos)
      << t.error().message;
  auto none = read_json_file(dir_ / "none.json");
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, gyro::Errc::io_error);
  EXPECT_NE(none.error().message.find("none.json"), std::string::npos);
}

}  // namespace
