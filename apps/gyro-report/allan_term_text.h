// gyro-report allan's term lines: one column's fitted IEEE 952 terms and
// their mean over the axes of an IMU stream, for the gyro and the
// accelerometer alike (each sensor's names and units come from its
// TermTable), with the unreliable marks a mean must keep.
//
//   text += axis_terms_text(fit, reliable, accel ? accel_term_table() : gyro_term_table());
//   text += mean_terms_text(gyro_axes, "noise terms", gyro_term_table());
#pragma once

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/accel_noise_terms.h"
#include "gyro/allan.h"
#include "gyro/noise_terms.h"

namespace gyro::report {

/// One analysed column: its name, curve and fit (both outliving the view),
/// and whether the fit's check passed (allan_fit_window.h).
struct AxisFit {
  std::string_view name;
  const AllanCurve* curve = nullptr;
  const NoiseFit* fit = nullptr;
  bool reliable = true;
};

/// How one sensor's terms print: every term in every unit, in order, each
/// with the fitted term it is; the heading of the users' units goes after
/// the term named `units_after`.
struct TermTable {
  std::vector<TermValue> (*describe)(const NoiseTerms& terms);
  std::string_view units_after;
  std::string_view units_heading;  ///< the whole line, '\n' included
};

/// The gyro's: gyro::describe() (deg/s units).
[[nodiscard]] const TermTable& gyro_term_table() noexcept;
/// The accelerometer's: gyro::describe_accel() (g units).
[[nodiscard]] const TermTable& accel_term_table() noexcept;

/// The term lines of one column (after the "IEEE 952 noise terms fitted
/// ..." line), each ending in '\n': an unresolved term says why
/// (term_value_text), and with `reliable` false each resolved term's label
/// starts "(unreliable) ".
std::string axis_terms_text(const NoiseFit& fit, bool reliable, const TermTable& table);

/// Sets the members "noise_terms" ({name: value}) and
/// "noise_terms_labelled" ([{name, label, value, unit, resolved}]) of one
/// column in `o`, in the table's names and units.
void add_terms_json(const NoiseFit& fit, const TermTable& table, nlohmann::ordered_json& o);

/// One term's mean over the axes; a term not resolved on an axis counts
/// there as the 0 its fit gives, and `unresolved_on` names those axes.
struct MeanTerm {
  TermValue value;
  std::vector<std::string_view> unresolved_on;
};

/// Every term's mean over `axes` (at least one), in the table's order.
std::vector<MeanTerm> mean_terms(std::span<const AxisFit> axes, const TermTable& table);

/// The block of the means, starting with an empty line and a title line
/// ("IEEE 952 <what>, mean over the axes (gx_dps, ...):"). Axes whose fit is
/// unreliable are named in an "UNRELIABLE" line, and a mean that takes a
/// resolved term from one is marked "(unreliable)", so no mark is lost.
std::string mean_terms_text(std::span<const AxisFit> axes, std::string_view what, const TermTable& table);

/// {name: mean over `axes`} of every term in the table.
nlohmann::ordered_json mean_terms_json(std::span<const AxisFit> axes, const TermTable& table);

/// The names of `axes` whose fit is unreliable, for the mean's JSON
/// ("..._unreliable_on").
nlohmann::ordered_json unreliable_axes_json(std::span<const AxisFit> axes);

/// The line naming the unreliable axes of a mean (ending in '\n'), empty
/// when every axis is reliable.
std::string unreliable_mean_line(std::span<const AxisFit> axes);

/// Whether the mean of a term over `axes` takes a resolved value from an
/// unreliable axis.
[[nodiscard]] bool mean_takes_unreliable(std::span<const AxisFit> axes, NoiseTerm term) noexcept;

}  // namespace gyro::report
