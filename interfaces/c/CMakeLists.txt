# The C interface (docs/c-api.md): libcasmf_c.so with the header casmf.h. The flat parameter
# array (casmf_flat) is shared with the UMAT, which needs no JSON.
add_library(casmf_flat STATIC src/flat.cpp)
target_include_directories(casmf_flat PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(casmf_flat PUBLIC casmf)

add_library(casmf_c SHARED src/casmf_c.cpp)
add_library(casmf::casmf_c ALIAS casmf_c)
target_include_directories(casmf_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(casmf_c PRIVATE casmf_flat casmf_json)
target_link_options(casmf_c PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/casmf_c.map -Wl,--no-undefined)
set_target_properties(casmf_c PROPERTIES
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/casmf_c.map
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
