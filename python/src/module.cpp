// python/src/module.cpp: the extension module gyrodrift._gyrodrift, which
// the package gyrodrift re-exports (python/gyrodrift/__init__.py). Each
// area's functions are bound in its own file (bindings.h).
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "gyro/version.h"

PYBIND11_MODULE(_gyrodrift, m) {
  m.doc() = "libgyro for Python: logs, fits, Allan deviation, noise terms, prediction, frames";
  m.attr("libgyro_version") = std::string(gyro::version());
  gyrodrift::bind_logs(m);
  gyrodrift::bind_allan(m);
  gyrodrift::bind_prediction(m);
  gyrodrift::bind_frames(m);
}
