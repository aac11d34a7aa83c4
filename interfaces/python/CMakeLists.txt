# The Python module `import casmf` (docs/python.md): a pybind11 extension casmf._casmf over the
# public headers of libcasmf, the driver and the calibration, and pure-Python readers of the SPH
# outputs. Built into ${CMAKE_BINARY_DIR}/python/casmf (put ${CMAKE_BINARY_DIR}/python on
# PYTHONPATH) and installed into CASMF_PYTHON_INSTALL_DIR under the prefix.
include(GNUInstallDirs)
set(CASMF_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/casmf)

# NO_EXTRAS: no link-time optimisation (its serial-LTRANS notes) and no stripping
pybind11_add_module(casmf_python MODULE NO_EXTRAS
  src/module.cpp
  src/json_convert.cpp
  src/material_bindings.cpp
  src/integrate_bindings.cpp
  src/path_bindings.cpp
  src/calibrate_bindings.cpp)
target_include_directories(casmf_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(casmf_python PRIVATE casmf casmf_json casmf_driver casmf_calibration)
set_target_properties(casmf_python PROPERTIES
  OUTPUT_NAME _casmf
  LIBRARY_OUTPUT_DIRECTORY ${CASMF_PYTHON_PACKAGE_DIR}
  # a shared libcasmf (BUILD_SHARED_LIBS) is found next to the installed package's prefix
  INSTALL_RPATH "$ORIGIN/../../..")

# The pure-Python part of the package, copied next to the extension (re-copied on change).
set(CASMF_PYTHON_SOURCES __init__.py _api.py sph.py)
foreach(f ${CASMF_PYTHON_SOURCES})
  configure_file(casmf/${f} ${CASMF_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

# Installed as <prefix>/lib/python3.X/site-packages/casmf unless set otherwise.
set(CASMF_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the casmf Python package (relative to the prefix)")
install(TARGETS casmf_python LIBRARY DESTINATION ${CASMF_PYTHON_INSTALL_DIR}/casmf)
list(TRANSFORM CASMF_PYTHON_SOURCES PREPEND casmf/)
install(FILES ${CASMF_PYTHON_SOURCES} DESTINATION ${CASMF_PYTHON_INSTALL_DIR}/casmf)
