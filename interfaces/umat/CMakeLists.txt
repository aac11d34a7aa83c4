# The Abaqus-convention UMAT (docs/umat.md): libcasmf_umat.so exporting umat_ only, with the
# library linked in (no JSON, no other casmf library needed at run time).
add_library(casmf_umat SHARED src/umat.cpp)
target_link_libraries(casmf_umat PRIVATE casmf_flat casmf)
target_link_options(casmf_umat PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/umat.map -Wl,--no-undefined)
set_target_properties(casmf_umat PROPERTIES
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/umat.map
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# casmf_umat_props: the PROPS of a material file (docs/umat.md).
enable_language(C)
add_executable(casmf_umat_props src/props_tool.c)
target_link_libraries(casmf_umat_props PRIVATE casmf_c)
install(TARGETS casmf_umat_props RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(casmf_umat_props PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
