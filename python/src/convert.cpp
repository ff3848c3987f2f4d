// Errors and arrays across the Python boundary (see convert.h).
#include "convert.h"

#include <Python.h>

#include <array>
#include <string>
#include <utility>

#include "gyro/noise_term_names.h"

namespace gyrodrift {

void raise(const gyro::Error& e) {
  // The classes live in Python (gyrodrift/_errors.py) so that they pickle
  // (Dask sends them back from workers) and carry plain attributes.
  py::object errors = py::module_::import("gyrodrift._errors");
  py::object cls = errors.attr("error_class")(static_cast<int>(e.code));
  py::object exc = cls(static_cast<int>(e.code), to_str(e.message));
  PyErr_SetObject(cls.ptr(), exc.ptr());
  throw py::error_already_set();
}

void raise_invalid(std::string message) {
  raise(gyro::Error{gyro::Errc::invalid_argument, std::move(message)});
}

DoubleArray::DoubleArray(py::handle obj, std::string_view what) {
  py::module_ np = py::module_::import("numpy");
  py::array a;
  try {
    a = np.attr("asarray")(obj);
  } catch (py::error_already_set& e) {
    raise_invalid(std::string(what) + ": not an array of numbers (" + std::string(py::str(e.value())) + ")");
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    raise_invalid(std::string(what) + ": expected an array of numbers, got dtype " +
                  std::string(py::str(a.dtype())) + " (convert it with numpy.asarray(x, dtype=float))");
  }
  if (a.ndim() != 1) {
    raise_invalid(std::string(what) + ": expected a 1-D array, got " + std::to_string(a.ndim()) +
                  " dimensions of shape " + std::string(py::str(py::tuple(a.attr("shape")))) +
                  " (pass one column, e.g. x[:, 0], or x.ravel())");
  }
  const bool f64 = a.dtype().is(py::dtype::of<double>());
  const bool contiguous = (a.flags() & py::array::c_style) != 0;
  if (f64 && contiguous) {
    array_ = py::reinterpret_borrow<py::array_t<double>>(a);
    borrowed_ = true;
    writable_ = a.writeable();
  } else {
    // The one conversion: a new contiguous float64 array the module owns.
    array_ = py::reinterpret_steal<py::array_t<double>>(
        np.attr("ascontiguousarray")(a, py::arg("dtype") = np.attr("float64")).release());
    borrowed_ = false;
    writable_ = true;
  }
  data_ = array_.data();
  size_ = static_cast<std::size_t>(array_.size());
}

namespace {
template <typename T>
py::array_t<T> vector_to_numpy(std::vector<T>&& values) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(owned->size())}, {static_cast<py::ssize_t>(sizeof(T))},
                        owned->data(), owner);
}
}  // namespace

py::array_t<double> to_numpy(std::vector<double>&& values) { return vector_to_numpy(std::move(values)); }
py::array_t<std::uint64_t> to_numpy(std::vector<std::uint64_t>&& values) {
  return vector_to_numpy(std::move(values));
}

gyro::NoiseTerms noise_terms_from_mapping(py::handle obj, MissingTerm missing) {
  py::object m = py::reinterpret_borrow<py::object>(obj);
  if (!py::hasattr(m, "keys"))
    raise_invalid("terms: expected noise_terms()'s result or a mapping of the terms' SI names");
  if (m.contains("noise_terms")) m = m["noise_terms"];
  if (!py::hasattr(m, "keys"))
    raise_invalid("terms['noise_terms']: expected a mapping of the terms' SI names");
  // The five IEEE terms, then the Gauss-Markov bias, as allan --json names them.
  constexpr std::size_t kIeee = static_cast<std::size_t>(gyro::NoiseTerm::gauss_markov);
  std::array<double, gyro::kNoiseTermFieldNames.size()> v{};
  bool any = false;
  std::string names;  // for the message when none is given
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string key(gyro::kNoiseTermFieldNames[i]);
    names += (i == 0 ? "" : ", ") + key;
    if (!m.contains(key)) {
      if (missing == MissingTerm::error && i < kIeee)
        raise_invalid("terms: expected noise_terms()'s result or its \"noise_terms\" (no " + key + ")");
      continue;
    }
    any = true;
    try {
      v[i] = m[py::str(key)].cast<double>();
    } catch (py::cast_error&) {
      raise_invalid("terms['" + key + "']: not a number");
    }
  }
  if (!any) raise_invalid("terms: none of " + names + " is given");
  return gyro::noise_terms_from_fields(v);
}

py::str to_str(std::string_view text) {
  PyObject* s = PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()), "replace");
  if (s == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(s);
}

}  // namespace gyrodrift
