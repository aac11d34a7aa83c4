# pytest suites of the Python module (docs/python.md): one ctest entry per test file, run by
# ${Python_EXECUTABLE} (Debian's /usr/bin/python3) with the built package on PYTHONPATH.
set(CASMF_PYTEST_ENV
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    "PYTHONDONTWRITEBYTECODE=1"
    "CASMF_BIN=${CMAKE_BINARY_DIR}/bin/casmf"
    "CASMF_DATA_DIR=${CMAKE_SOURCE_DIR}/data"
    "CASMF_BUILD_DIR=${CMAKE_BINARY_DIR}"
    "CASMF_PYTHON_INSTALL_DIR=${CASMF_PYTHON_INSTALL_DIR}"
    "OMP_NUM_THREADS=1")

# casmf_add_pytest(NAME FILE): ctest entry python.NAME running pytest on FILE.
function(casmf_add_pytest name file)
  add_test(NAME python.${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${CASMF_PYTEST_ENV}" TIMEOUT 300)
endfunction()

file(GLOB CASMF_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(f ${CASMF_PYTESTS})
  get_filename_component(n ${f} NAME_WE)
  casmf_add_pytest(${n} ${f})
endforeach()

# The independent pure-Python integrator's checks: their own CMakeLists.txt if they bring one
# (it can call casmf_add_pytest), otherwise each independent/test_*.py as python.independent.*.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/independent/CMakeLists.txt)
  add_subdirectory(independent)
else()
  file(GLOB CASMF_PYTESTS_INDEPENDENT CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/independent/test_*.py)
  foreach(f ${CASMF_PYTESTS_INDEPENDENT})
    get_filename_component(n ${f} NAME_WE)
    casmf_add_pytest(independent.${n} ${f})
  endforeach()
endif()
