# libcasmf: the constitutive library. Its core depends on Eigen alone.
add_library(casmf
  src/sfcc.cpp
  src/permeability.cpp
  src/parameters.cpp
  src/return_mapping.cpp
  src/explicit_reference.cpp)
add_library(casmf::casmf ALIAS casmf)
target_include_directories(casmf PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(casmf PUBLIC Eigen3::Eigen)
target_compile_features(casmf PUBLIC cxx_std_20)
