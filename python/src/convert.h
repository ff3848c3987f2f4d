// python/src/convert.h: what every binding of the gyrodrift module shares:
// gyro::Error -> a gyrodrift.Error subclass, numpy arrays <-> spans, and
// the dict shapes of libgyro's structs.
//
// The caller's contract: every function here is called with the GIL held.
//
//   auto t = gyrodrift::as_doubles(obj, "t");      // a 1-D float64 view or one converted copy
//   auto fit = gyro::fit_line(t.span(), y.span());
//   if (!fit) gyrodrift::raise(fit.error());       // never returns
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/noise_terms.h"
#include "gyro/result.h"

namespace gyrodrift {

namespace py = pybind11;

/// Raises the gyrodrift.Error subclass of `e.code` (gyrodrift._errors)
/// carrying the code and the message. Never returns.
[[noreturn]] void raise(const gyro::Error& e);

/// Raises gyrodrift.InvalidArgument with `message`. Never returns.
[[noreturn]] void raise_invalid(std::string message);

/// A 1-D float64 array over a Python object: the object's own buffer when
/// it already is a C-contiguous float64 numpy array (no copy), else one
/// converted copy (numpy's `asarray(obj, dtype=float64)`, made contiguous).
/// Anything that is not numbers, or has more than one dimension, raises
/// gyrodrift.InvalidArgument naming `what`.
class DoubleArray {
 public:
  DoubleArray(py::handle obj, std::string_view what);
  [[nodiscard]] std::span<const double> span() const noexcept { return {data_, size_}; }
  /// True when the caller's buffer itself is read (no conversion was made).
  [[nodiscard]] bool borrowed() const noexcept { return borrowed_; }
  /// A writable view (only valid when the array is not borrowed, or when
  /// the caller's array is writable and the caller asked for it).
  [[nodiscard]] std::span<double> mutable_span() noexcept { return {const_cast<double*>(data_), size_}; }
  [[nodiscard]] bool writable() const noexcept { return writable_; }

 private:
  py::array_t<double> array_;
  const double* data_ = nullptr;
  std::size_t size_ = 0;
  bool borrowed_ = false;
  bool writable_ = false;
};

/// A numpy array that takes over `values` (no copy: the vector moves into a
/// capsule that the array owns).
py::array_t<double> to_numpy(std::vector<double>&& values);
/// The same for unsigned counts.
py::array_t<std::uint64_t> to_numpy(std::vector<std::uint64_t>&& values);

/// How noise_terms_from_mapping() reads a term the mapping does not have.
enum class MissingTerm {
  zero,   ///< as 0, so a mapping may name only the terms it knows (some must be there)
  error,  ///< an error, for the five IEEE terms (a fit's result has them all)
};

/// The noise terms in `obj`: noise_terms()'s result (its "noise_terms") or a
/// mapping with the SI names of `gyro-report allan --json`
/// (quantization_deg, angle_random_walk_dps_per_sqrt_hz,
/// bias_instability_dps, rate_random_walk_dps_per_sqrt_s, rate_ramp_dps2)
/// and the Gauss-Markov bias's gauss_markov_sd_dps and gauss_markov_tau_s
/// (missing: 0, whatever `missing` says, as in a fit from before that term).
/// Raises InvalidArgument for anything else, naming the key: not a mapping,
/// a value that is not a number, with MissingTerm::error a missing IEEE
/// term, with MissingTerm::zero none of the seven keys. The values are not
/// checked (the libgyro call that takes them does).
gyro::NoiseTerms noise_terms_from_mapping(py::handle obj, MissingTerm missing);

/// A Python str from text that may not be valid UTF-8 (file names, log
/// text): invalid bytes become U+FFFD instead of raising.
py::str to_str(std::string_view text);

}  // namespace gyrodrift
