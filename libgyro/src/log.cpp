// The run log reader (gyro/log.h tells the whole story; the reading itself is
// the project's one CSV reader, csv_table_reader.h).
#include "gyro/log.h"

#include "csv_table_reader.h"
#include "decimal_parse.h"

namespace gyro {

std::optional<double> parse_log_number(std::string_view text) noexcept {
  return detail::parse_number_field(text);
}

std::optional<std::string_view> LogInfo::get(std::string_view key) const {
  for (const auto& [k, v] : metadata) {
    if (k == key) return std::string_view(v);
  }
  return std::nullopt;
}

struct LogReader::Impl {
  std::unique_ptr<detail::CsvTableReader> table;
};

LogReader::LogReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LogReader::LogReader(LogReader&&) noexcept = default;
LogReader& LogReader::operator=(LogReader&&) noexcept = default;
LogReader::~LogReader() = default;

Result<LogReader> LogReader::open(const std::filesystem::path& path) { return open(path, LogReadOptions{}); }

Result<LogReader> LogReader::open(const std::filesystem::path& path, const LogReadOptions& options) {
  auto table = detail::open_csv_table(path, options, detail::kRunLogSchema);
  if (!table) return std::move(table).error();
  return LogReader(std::make_unique<Impl>(Impl{std::move(*table)}));
}

Result<LogReader> LogReader::from_text(std::string source, std::string_view text) {
  return from_text(std::move(source), text, LogReadOptions{});
}

Result<LogReader> LogReader::from_text(std::string source, std::string_view text,
                                       const LogReadOptions& options) {
  auto table = detail::csv_table_from_text(std::move(source), text, options, detail::kRunLogSchema);
  if (!table) return std::move(table).error();
  return LogReader(std::make_unique<Impl>(Impl{std::move(*table)}));
}

const LogInfo& LogReader::info() const noexcept { return impl_->table->info; }
Result<std::span<const LogRow>> LogReader::next_batch() { return impl_->table->next_batch(); }
std::uint64_t LogReader::rows_read() const noexcept { return impl_->table->rows; }
const std::vector<std::string>& LogReader::warnings() const noexcept { return impl_->table->warnings; }

}  // namespace gyro
