# The thaw-mechanism closed forms (docs/thaw-mechanism.md), part of casmf_sph_verification,
# and their tests: limits, hand values, the project's Neumann solution, an enthalpy finite-volume
# run, a CASM-F element in simple shear and every number the page quotes.
add_executable(test_thaw
  ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_closed_forms.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_neumann.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_scene_figures.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_casmf_simple_shear.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_slope_scene_fs.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_profile_compare.cpp)
target_link_libraries(test_thaw PRIVATE GTest::gtest_main casmf_sph_verification)
target_compile_definitions(test_thaw PRIVATE CASMF_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
set_target_properties(test_thaw PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(test_thaw DISCOVERY_TIMEOUT 120 TEST_PREFIX "thaw.")
