// The raw rate stream: frames -> samples -> file (see gyro/rate_log.h).
#include "gyro/rate_log.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <iterator>
#include <limits>

#include "metadata_check.h"
#include "text_file_writer.h"

namespace gyro {

RateStreamAssembler::RateStreamAssembler(std::uint32_t interval_us, double lsb_per_dps)
    : interval_s_(static_cast<double>(interval_us) * 1e-6), lsb_per_dps_(lsb_per_dps) {}

std::vector<RateSample> RateStreamAssembler::add(const wire::RateFrame& frame) {
  std::vector<RateSample> out;
  // How far ahead of the expected slot this frame is, modulo 2^16; half the
  // circle or more means behind.
  const auto ahead = static_cast<std::uint16_t>(frame.seq - static_cast<std::uint16_t>(next_ & 0xFFFFu));
  if (received_ != 0 && ahead >= 0x8000u) {
    ++stale_;
    return out;
  }
  const std::uint64_t slot = next_ + ahead;
  out.reserve(ahead + 1u);
  for (std::uint64_t k = next_; k < slot; ++k) {
    RateSample lost;
    lost.seq = k;
    lost.t_s = static_cast<double>(k) * interval_s_;
    lost.rate_dps = std::numeric_limits<double>::quiet_NaN();
    lost.lost = true;
    out.push_back(lost);
  }
  lost_ += ahead;
  RateSample s;
  s.seq = slot;
  s.t_s = static_cast<double>(slot) * interval_s_;
  s.raw_lsb = frame.raw_z;
  s.rate_dps = static_cast<double>(frame.raw_z) / lsb_per_dps_;
  out.push_back(s);
  next_ = slot + 1;
  ++received_;
  return out;
}

struct RateLogWriter::Impl {
  explicit Impl(detail::TextFileWriter f) : file(std::move(f)) {}
  detail::TextFileWriter file;
};

RateLogWriter::RateLogWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RateLogWriter::RateLogWriter(RateLogWriter&&) noexcept = default;
RateLogWriter& RateLogWriter::operator=(RateLogWriter&&) noexcept = default;
RateLogWriter::~RateLogWriter() = default;

Result<RateLogWriter> RateLogWriter::create(
    const std::filesystem::path& path, std::uint32_t interval_us, double lsb_per_dps,
    const std::vector<std::pair<std::string, std::string>>& extra_metadata, CreateMode mode) {
  const auto invalid = [](std::string message) { return make_error(Errc::invalid_argument, std::move(message)); };
  if (interval_us == 0) return invalid("a rate stream needs an interval > 0 us");
  if (!(lsb_per_dps > 0.0) || !std::isfinite(lsb_per_dps))
    return invalid(fmt::format("the sensitivity must be > 0 LSB per deg/s, got {}", lsb_per_dps));
  static constexpr std::array<std::string_view, 2> kWriterKeys{"interval_us", "sensitivity_lsb_per_dps"};
  if (auto ok = detail::check_extra_metadata(extra_metadata, kWriterKeys); !ok) return ok.error();
  auto file = detail::TextFileWriter::create(path, mode);
  if (!file) return file.error();
  auto impl = std::make_unique<Impl>(std::move(*file));
  auto out = std::back_inserter(impl->file.buffer());
  fmt::format_to(out, "{}\n# interval_us: {}\n# sensitivity_lsb_per_dps: {}\n", kRateLogMagic, interval_us,
                 lsb_per_dps);
  for (const auto& [key, value] : extra_metadata) fmt::format_to(out, "# {}: {}\n", key, value);
  impl->file.buffer() += "seq,t_s,rate_dps,raw_lsb\n";
  return RateLogWriter(std::move(impl));
}

Result<void> RateLogWriter::write(const RateSample& s) {
  detail::TextFileWriter& f = impl_->file;
  if (auto bad = f.unusable()) return *bad;
  auto out = std::back_inserter(f.buffer());
  if (s.lost || !std::isfinite(s.rate_dps)) {
    fmt::format_to(out, "{},{:.6f},nan,nan\n", s.seq, s.t_s);
  } else {
    fmt::format_to(out, "{},{:.6f},{:.6f},{}\n", s.seq, s.t_s, s.rate_dps, s.raw_lsb);
  }
  return f.push_if_full();
}

Result<void> RateLogWriter::flush(bool durable) { return impl_->file.flush(durable); }
Result<void> RateLogWriter::close() { return impl_->file.close(); }
const std::filesystem::path& RateLogWriter::path() const noexcept { return impl_->file.path(); }

}  // namespace gyro
