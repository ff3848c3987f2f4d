// huge_pages.h (internal): asks the kernel to back a large array with
// transparent huge pages, so that writing it the first time costs a page
// fault per 2 MiB rather than per 4 KiB (for the 80 MB of a 10^7-sample
// series: 40 faults, not 20,000). Only a hint: nothing else changes.
//
//   v.reserve(rows);
//   gyro::detail::advise_huge_pages(v.data(), v.capacity() * sizeof(double));
#pragma once

#include <cstddef>

namespace gyro::detail {

/// Advises the whole pages inside [data, data + bytes) to be huge pages.
/// Ranges under 4 MiB are left alone (a huge page there would mostly be
/// memory the array never uses). Does nothing where the system has no such
/// advice; never fails.
void advise_huge_pages(void* data, std::size_t bytes) noexcept;

}  // namespace gyro::detail
