// python/src/bindings.h: the parts of the gyrodrift module, one function
// per area, each adding its functions (with their docstrings) to `m`.
#pragma once

#include <pybind11/pybind11.h>

namespace gyrodrift {

void bind_logs(
    pybind11::module_& m);  ///< read_log, read_rate_stream, fit_line, fit_run, aggregate, summarize
void bind_allan(pybind11::module_& m);       ///< allan, allan_phase, allan_timed, noise_terms
void bind_prediction(pybind11::module_& m);  ///< predict, recommend
void bind_frames(pybind11::module_& m);      ///< decode

}  // namespace gyrodrift
