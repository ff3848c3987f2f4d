# GYRO_PYTHON: the Python module gyrodrift (python/). On by default when
# gyro-drift is the top-level project and pybind11, the Python headers and
# an interpreter with numpy are found; the interpreter is GYRO_PYTHON3
# (Debian's /usr/bin/python3, the one the tests run, unless given), so that
# the module is built for the Python that imports it.
find_program(GYRO_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GYRO_PYTHON3)
  find_program(GYRO_PYTHON3 NAMES python3)
endif()

set(_gyro_python_default OFF)
# pybind11 finds the interpreter with CMake's FindPython, told which one.
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE "${GYRO_PYTHON3}")
if(PROJECT_IS_TOP_LEVEL AND GYRO_PYTHON3)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND)
    execute_process(COMMAND "${GYRO_PYTHON3}" -c "import numpy, sysconfig, os; assert os.path.exists(os.path.join(sysconfig.get_paths()['include'], 'Python.h'))"
                    RESULT_VARIABLE _gyro_numpy_rc OUTPUT_QUIET ERROR_QUIET)
    if(_gyro_numpy_rc EQUAL 0)
      set(_gyro_python_default ON)
    endif()
  endif()
endif()
option(GYRO_PYTHON "Build the Python module gyrodrift (needs pybind11 and numpy)" ${_gyro_python_default})
if(GYRO_PYTHON)
  message(STATUS "gyro-drift: the Python module gyrodrift is built for ${GYRO_PYTHON3}")
elseif(PROJECT_IS_TOP_LEVEL)
  message(STATUS "gyro-drift: the Python module is not built (GYRO_PYTHON=OFF; it needs pybind11-dev, python3-dev and python3-numpy)")
endif()
