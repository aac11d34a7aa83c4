cmake_minimum_required(VERSION 3.20)
project(casmf VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(CASMF_BUILD_APPS "Build the casmf executable and the rooms above libcasmf" ON)
option(CASMF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CASMF_BUILD_PYTHON "Build the Python module casmf (interfaces/python, pybind11-dev)" ON)

add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The git commit goes into provenance blocks.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE CASMF_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CASMF_GIT_COMMIT)
  set(CASMF_GIT_COMMIT "unknown")
endif()

include(GNUInstallDirs)  # before the rooms: their install rules and RPATHs use its dirs
add_subdirectory(libcasmf)

if(CASMF_BUILD_APPS)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(SUNDIALS REQUIRED)
  find_package(OpenMP REQUIRED)
  add_subdirectory(libcasmf/json)
  add_subdirectory(interfaces/c)
  add_subdirectory(interfaces/umat)
  add_subdirectory(driver)
  add_subdirectory(calibration)
  add_subdirectory(sph)
  add_subdirectory(app)
endif()

if(CASMF_BUILD_PYTHON AND CASMF_BUILD_APPS)
  # Debian's interpreter (it has numpy, scipy, matplotlib and pytest) unless told otherwise.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  add_subdirectory(interfaces/python)
endif()

if(CASMF_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
  if(CASMF_BUILD_PYTHON AND CASMF_BUILD_APPS)
    add_subdirectory(tests/python)
  endif()
endif()

# Installation: the core library (Eigen only) and its CMake package.
include(CMakePackageConfigHelpers)
install(TARGETS casmf EXPORT casmfTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY libcasmf/include/casmf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT casmfTargets NAMESPACE casmf:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/casmf)
configure_package_config_file(cmake/casmfConfig.cmake.in ${CMAKE_BINARY_DIR}/casmfConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/casmf)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/casmfConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
# The C interface (libcasmf_c.so, casmf.h) and the UMAT (libcasmf_umat.so): docs/c-api.md, umat.md.
if(CASMF_BUILD_APPS)
  install(TARGETS casmf_c casmf_umat LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES interfaces/c/include/casmf.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(FILES ${CMAKE_BINARY_DIR}/casmfConfig.cmake ${CMAKE_BINARY_DIR}/casmfConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/casmf)
