# The Python module's tests (pytest), run by the interpreter the module was
# built for, on the package in the build tree. The comparisons with the C++
# programs run gyro-report itself (GYRO_REPORT) when the apps are built.
set(_gyro_pytest_env
  "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}/..;PYTHONDONTWRITEBYTECODE=1"
  "GYRO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
if(TARGET gyro-report)
  list(APPEND _gyro_pytest_env "GYRO_REPORT=$<TARGET_FILE:gyro-report>")
endif()

# One ctest test per file, so that CI runs them two at a time and a failure names its area.
foreach(area logs fit allan prediction frames errors dask)
  add_test(NAME python_${area}
           COMMAND ${GYRO_PYTHON3} -m pytest -q -p no:cacheprovider -rs
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${area}.py)
  set_tests_properties(python_${area} PROPERTIES LABELS python TIMEOUT 300
                       ENVIRONMENT "${_gyro_pytest_env}")
endforeach()
