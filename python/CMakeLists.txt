# The Python module gyrodrift: the extension gyrodrift._gyrodrift (pybind11
# over libgyro) and the package around it (gyrodrift/*.py). The build tree
# holds an importable package: build/<preset>/python/gyrodrift/, its .py
# files linked to the sources, which the tests put on PYTHONPATH.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(GYRO_PYTHON_PACKAGE_DIR "${CMAKE_CURRENT_BINARY_DIR}/gyrodrift")
pybind11_add_module(_gyrodrift MODULE
  src/module.cpp
  src/convert.cpp
  src/bind_logs.cpp
  src/bind_allan.cpp
  src/bind_prediction.cpp
  src/bind_frames.cpp)
target_link_libraries(_gyrodrift PRIVATE gyro::gyro)
set_target_properties(_gyrodrift PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${GYRO_PYTHON_PACKAGE_DIR}")
gyro_target_warnings(_gyrodrift)

# The package's pure-Python files, linked into the build tree (edits need no rebuild).
file(GLOB _gyro_py_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/gyrodrift/*.py"
     "${CMAKE_CURRENT_SOURCE_DIR}/gyrodrift/*.pyi" "${CMAKE_CURRENT_SOURCE_DIR}/gyrodrift/py.typed")
file(MAKE_DIRECTORY "${GYRO_PYTHON_PACKAGE_DIR}")
foreach(f ${_gyro_py_files})
  get_filename_component(name ${f} NAME)
  file(CREATE_LINK "${f}" "${GYRO_PYTHON_PACKAGE_DIR}/${name}" SYMBOLIC)
endforeach()

if(GYRO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
