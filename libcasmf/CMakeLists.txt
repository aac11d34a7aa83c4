# libcasmf: the constitutive library. Its core depends on Eigen alone.
add_library(casmf
  src/sfcc.cpp
  src/permeability.cpp
  src/parameters.cpp
  src/return_mapping.cpp
  src/step_paths.cpp
  src/newton.cpp
  src/log_return.cpp
  src/explicit_reference.cpp)
add_library(casmf::casmf ALIAS casmf)
target_include_directories(casmf PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(casmf PUBLIC Eigen3::Eigen)
# The core is C++17 so that C++17 host codes (finite-element programs, UMAT wrappers) can embed
# it; its consumers need C++17 or later. The rest of the project builds as C++20.
target_compile_features(casmf PUBLIC cxx_std_17)
set_target_properties(casmf PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
