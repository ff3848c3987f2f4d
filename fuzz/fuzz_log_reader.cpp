// Fuzz target for the run log reader (gyro/log.h): any bytes given to
// LogReader::from_text must never crash, hang or touch memory they should
// not (ASan+UBSan), and the reader must keep its promises:
// - every error message and every warning starts with "<source>:";
// - every row handed out has finite t_s and yaw_deg;
// - the outcome does not depend on the batch size (read once with the
//   default batch, once a row at a time: same rows, same error, same
//   warnings; after an error the failing batch's rows are not handed out).
// Seeds: fuzz/corpus/log_reader/.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/log.h"

namespace {

constexpr std::string_view kSource = "fuzz.csv";

bool starts_with_source(const std::string& message) {
  return message.size() > kSource.size() && message.compare(0, kSource.size(), kSource) == 0 &&
         message[kSource.size()] == ':';
}

void check(bool ok) {
  if (!ok) std::abort();
}

struct Outcome {
  bool opened = false;
  std::vector<gyro::LogRow> rows;
  std::string error;
  std::vector<std::string> warnings;
};

Outcome read(std::string_view text, std::size_t batch_rows) {
  Outcome out;
  auto reader = gyro::LogReader::from_text(std::string(kSource), text, {.block_bytes = 64, .batch_rows = batch_rows});
  if (!reader) {
    check(starts_with_source(reader.error().message));
    out.error = reader.error().message;
    return out;
  }
  out.opened = true;
  check(reader->info().samples >= 1 && reader->info().round >= 1);
  for (;;) {
    auto batch = reader->next_batch();
    if (!batch) {
      check(starts_with_source(batch.error().message));
      out.error = batch.error().message;
      break;
    }
    if (batch->empty()) break;
    check(batch->size() <= batch_rows);
    for (const gyro::LogRow& row : *batch) {
      check(std::isfinite(row.t_s) && std::isfinite(row.yaw_deg));
      out.rows.push_back(row);
    }
  }
  check(reader->rows_read() == out.rows.size());
  for (const std::string& w : reader->warnings()) check(starts_with_source(w));
  out.warnings = reader->warnings();
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(data, data + size);
  const Outcome a = read(text, gyro::kLogBatchRows);
  const Outcome b = read(text, 1);
  check(a.opened == b.opened && a.error == b.error && a.warnings == b.warnings);
  // After an error the rows of the failing batch are not handed out, so
  // with an error the default-batch rows are a prefix of the one-row ones.
  check(a.error.empty() ? a.rows.size() == b.rows.size() : a.rows.size() <= b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    check(a.rows[i].t_s == b.rows[i].t_s && a.rows[i].yaw_deg == b.rows[i].yaw_deg);
  }
  return 0;
}
