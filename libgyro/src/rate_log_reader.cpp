// The rate stream reader (gyro/rate_log.h), on the project's CSV reader.
#include <fmt/format.h>

#include <cmath>

#include "csv_table_reader.h"
#include "decimal_parse.h"
#include "gyro/rate_log.h"
#include "gyro/text_escape.h"

namespace gyro {

struct RateLogReader::Impl {
  std::unique_ptr<detail::CsvTableReader> table;
};

RateLogReader::RateLogReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RateLogReader::RateLogReader(RateLogReader&&) noexcept = default;
RateLogReader& RateLogReader::operator=(RateLogReader&&) noexcept = default;
RateLogReader::~RateLogReader() = default;

Result<RateLogReader> RateLogReader::checked(std::unique_ptr<Impl> impl) {
  RateLogReader r(std::move(impl));
  if (auto v = r.info().get("interval_us")) {
    const auto us = detail::parse_number_field(*v);
    if (!us || !(*us > 0.0)) {
      return make_error(
          Errc::parse_error,
          fmt::format("{}: metadata 'interval_us': expected a positive number of microseconds, got {}",
                      r.info().source, quoted_excerpt(*v)));
    }
    r.interval_us_ = *us;
  }
  return r;
}

Result<RateLogReader> RateLogReader::open(const std::filesystem::path& path, const LogReadOptions& options) {
  auto table = detail::open_csv_table(path, options, detail::kRateStreamSchema);
  if (!table) return std::move(table).error();
  return checked(std::make_unique<Impl>(Impl{std::move(*table)}));
}

Result<RateLogReader> RateLogReader::from_text(std::string source, std::string_view text,
                                               const LogReadOptions& options) {
  auto table = detail::csv_table_from_text(std::move(source), text, options, detail::kRateStreamSchema);
  if (!table) return std::move(table).error();
  return checked(std::make_unique<Impl>(Impl{std::move(*table)}));
}

const LogInfo& RateLogReader::info() const noexcept { return impl_->table->info; }

Result<std::span<const RateRow>> RateLogReader::next_batch() {
  auto batch = impl_->table->next_batch();
  if (!batch) return std::move(batch).error();
  rows_.resize(batch->size());
  for (std::size_t i = 0; i < batch->size(); ++i) rows_[i] = RateRow{(*batch)[i].t_s, (*batch)[i].yaw_deg};
  return std::span<const RateRow>(rows_.data(), rows_.size());
}

Result<void> RateLogReader::append_rest(std::vector<double>& t_s, std::vector<double>& rate_dps) {
  return impl_->table->append_rest(t_s, rate_dps);
}

std::uint64_t RateLogReader::rows_read() const noexcept { return impl_->table->rows; }
std::uint64_t RateLogReader::bytes_read() const noexcept { return impl_->table->bytes_consumed(); }
const std::vector<std::string>& RateLogReader::warnings() const noexcept { return impl_->table->warnings; }

}  // namespace gyro
