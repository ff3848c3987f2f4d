// The IMU stream: frames -> samples -> file (see gyro/imu_log.h).
#include "gyro/imu_log.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "csv_table_reader.h"  // split_csv_fields
#include "metadata_check.h"
#include "text_file_writer.h"

namespace gyro {
namespace {

constexpr std::array<std::string_view, kImuChannelCount> kNames{"gx", "gy", "gz", "ax", "ay", "az", "temp"};
constexpr std::array<std::string_view, kImuChannelCount> kColumns{"gx_dps", "gy_dps", "gz_dps", "ax_g",
                                                                  "ay_g",   "az_g",   "temp_c"};
// The keys the writer sets itself (a caller's metadata may not repeat them).
constexpr std::array<std::string_view, 6> kWriterKeys{
    "interval_us",           "channels",       "sensitivity_lsb_per_dps",
    "sensitivity_lsb_per_g", "temp_lsb_per_c", "temp_offset_c"};

std::string allowed_names() {
  std::string s;
  for (std::string_view n : kNames) s += s.empty() ? std::string(n) : "," + std::string(n);
  return s;
}

}  // namespace

std::string_view channel_name(ImuChannel c) noexcept { return kNames[static_cast<std::size_t>(c)]; }
std::string_view column_name(ImuChannel c) noexcept { return kColumns[static_cast<std::size_t>(c)]; }

Result<ImuChannels> ImuChannels::parse(std::string_view list) {
  ImuChannels set;
  std::vector<std::string_view> items;
  detail::split_csv_fields(list, ',', false, items);  // the library's one field splitter
  for (const std::string_view item : items) {
    if (item.empty())
      return make_error(
          Errc::invalid_argument,
          fmt::format("channel list '{}': an empty item (give names separated by commas, from {})", list,
                      allowed_names()));
    const auto it = std::find(kNames.begin(), kNames.end(), item);
    if (it == kNames.end())
      return make_error(
          Errc::invalid_argument,
          fmt::format("channel list '{}': unknown channel '{}' (known: {})", list, item, allowed_names()));
    const auto c = static_cast<ImuChannel>(it - kNames.begin());
    if (set.has(c))
      return make_error(Errc::invalid_argument,
                        fmt::format("channel list '{}': '{}' given twice", list, item));
    set = set.with(c);
  }
  return set;
}

std::vector<ImuChannel> ImuChannels::channels() const {
  std::vector<ImuChannel> out;
  for (std::size_t k = 0; k < kImuChannelCount; ++k)
    if (has(static_cast<ImuChannel>(k))) out.push_back(static_cast<ImuChannel>(k));
  return out;
}

std::string ImuChannels::list() const {
  std::string s;
  for (ImuChannel c : channels()) {
    if (!s.empty()) s += ',';
    s += channel_name(c);
  }
  return s;
}

double ImuSample::value(ImuChannel c, const ImuScale& scale) const noexcept {
  if (lost) return std::numeric_limits<double>::quiet_NaN();
  const std::int16_t r = raw[static_cast<std::size_t>(c)];
  switch (c) {
    case ImuChannel::gx:
    case ImuChannel::gy:
    case ImuChannel::gz:
      return static_cast<double>(r) / scale.lsb_per_dps;
    case ImuChannel::ax:
    case ImuChannel::ay:
    case ImuChannel::az:
      return static_cast<double>(r) / scale.lsb_per_g;
    case ImuChannel::temp:
      return temp_c(r);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

ImuStreamAssembler::ImuStreamAssembler(std::uint32_t interval_us) : slots_(interval_us, 1.0) {}

std::vector<ImuSample> ImuStreamAssembler::add(const wire::ImuFrame& frame) {
  std::vector<ImuSample> out;
  const std::vector<RateSample> slots = slots_.add(wire::RateFrame{frame.seq, frame.gyro[2]});
  out.reserve(slots.size());
  for (const RateSample& r : slots) {
    ImuSample s;
    s.seq = r.seq;
    s.t_s = r.t_s;
    s.lost = r.lost;
    out.push_back(s);
  }
  if (!out.empty()) {  // the last one is the frame's own slot
    ImuSample& own = out.back();
    own.raw = {frame.gyro[0],  frame.gyro[1],  frame.gyro[2], frame.accel[0],
               frame.accel[1], frame.accel[2], frame.temp_raw};
  }
  return out;
}

struct ImuLogWriter::Impl {
  Impl(detail::TextFileWriter f, std::vector<ImuChannel> c, ImuScale s)
      : file(std::move(f)), channels(std::move(c)), scale(s) {}
  detail::TextFileWriter file;
  std::vector<ImuChannel> channels;
  ImuScale scale;
};

ImuLogWriter::ImuLogWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ImuLogWriter::ImuLogWriter(ImuLogWriter&&) noexcept = default;
ImuLogWriter& ImuLogWriter::operator=(ImuLogWriter&&) noexcept = default;
ImuLogWriter::~ImuLogWriter() = default;

Result<ImuLogWriter> ImuLogWriter::create(
    const std::filesystem::path& path, std::uint32_t interval_us, ImuChannels channels, const ImuScale& scale,
    const std::vector<std::pair<std::string, std::string>>& extra_metadata, CreateMode mode) {
  const auto invalid = [](std::string message) {
    return make_error(Errc::invalid_argument, std::move(message));
  };
  if (interval_us == 0) return invalid("an IMU stream needs an interval > 0 us");
  if (channels.empty())
    return invalid(fmt::format("an IMU stream needs at least one channel (from {})", allowed_names()));
  const auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  if (!positive(scale.lsb_per_dps))
    return invalid(fmt::format("the gyro sensitivity must be > 0 LSB per deg/s, got {}", scale.lsb_per_dps));
  if (!positive(scale.lsb_per_g))
    return invalid(
        fmt::format("the accelerometer sensitivity must be > 0 LSB per g, got {}", scale.lsb_per_g));
  if (auto ok = detail::check_extra_metadata(extra_metadata, kWriterKeys); !ok) return ok.error();
  auto file = detail::TextFileWriter::create(path, mode);
  if (!file) return file.error();
  auto impl = std::make_unique<Impl>(std::move(*file), channels.channels(), scale);
  auto out = std::back_inserter(impl->file.buffer());
  fmt::format_to(out,
                 "{}\n# interval_us: {}\n# channels: {}\n# sensitivity_lsb_per_dps: {}\n"
                 "# sensitivity_lsb_per_g: {}\n# temp_lsb_per_c: {}\n# temp_offset_c: {}\n",
                 kImuLogMagic, interval_us, channels.list(), scale.lsb_per_dps, scale.lsb_per_g, kTempLsbPerC,
                 kTempOffsetC);
  for (const auto& [key, value] : extra_metadata) fmt::format_to(out, "# {}: {}\n", key, value);
  impl->file.buffer() += "seq,t_s";
  for (ImuChannel c : impl->channels) fmt::format_to(out, ",{}", column_name(c));
  impl->file.buffer() += '\n';
  return ImuLogWriter(std::move(impl));
}

Result<void> ImuLogWriter::write(const ImuSample& s) {
  detail::TextFileWriter& f = impl_->file;
  if (auto bad = f.unusable()) return *bad;
  auto out = std::back_inserter(f.buffer());
  fmt::format_to(out, "{},{:.6f}", s.seq, s.t_s);
  for (ImuChannel c : impl_->channels) {
    if (s.lost) {
      f.buffer() += ",nan";
    } else {
      fmt::format_to(out, ",{:.6f}", s.value(c, impl_->scale));
    }
  }
  f.buffer() += '\n';
  return f.push_if_full();
}

Result<void> ImuLogWriter::flush(bool durable) { return impl_->file.flush(durable); }
Result<void> ImuLogWriter::close() { return impl_->file.close(); }
const std::filesystem::path& ImuLogWriter::path() const noexcept { return impl_->file.path(); }

}  // namespace gyro
