if(NOT TARGET casmf_sph)
  return()
endif()
# The thaw-mechanism closed forms (docs/thaw-mechanism.md) and their tests, as their own
# executable until they move into the verification target. The closed forms need std only;
# the test links casmf_sph for the project's Neumann freezing solution (sph/reference.hpp) and
# for libcasmf (a CASM-F element in simple shear).
add_executable(test_thaw
  ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_closed_forms.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_neumann.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_scene_figures.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_casmf_simple_shear.cpp
  ${CMAKE_SOURCE_DIR}/sph/verification_thaw/thaw_closed_forms.cpp)
target_include_directories(test_thaw PRIVATE ${CMAKE_SOURCE_DIR}/sph/verification_thaw)
target_link_libraries(test_thaw PRIVATE GTest::gtest_main casmf_sph)
target_compile_definitions(test_thaw PRIVATE CASMF_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
set_target_properties(test_thaw PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(test_thaw DISCOVERY_TIMEOUT 120 TEST_PREFIX "thaw.")
