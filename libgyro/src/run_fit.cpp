// A run log to its drift fit (gyro/run_fit.h).
#include "gyro/run_fit.h"

#include <fmt/format.h>

#include "gyro/drift.h"

namespace gyro {

Result<RunLogFit> fit_run_log(const std::filesystem::path& path, const RunFitOptions& options) {
  auto reader = LogReader::open(path, options.read);
  if (!reader) return std::move(reader).error();
  StreamingLineFit fit;
  for (;;) {
    auto batch = reader->next_batch();
    if (!batch) return std::move(batch).error();
    if (batch->empty()) break;
    for (const LogRow& row : *batch) fit.add(row.t_s, drift_error_deg(row.yaw_deg, options.target_deg));
    if (options.on_batch) options.on_batch(*batch, reader->rows_read());
  }
  auto line = fit.result();
  if (!line) {
    return make_error(line.error().code, fmt::format("{}: cannot fit the drift error: {}",
                                                     reader->info().source, line.error().message));
  }
  return RunLogFit{reader->info(), *line, reader->warnings()};
}

}  // namespace gyro
