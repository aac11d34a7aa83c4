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

# The law thaw-elastic and the transfer at thaw (solver internals: sph/src on the include path).
add_executable(test_thaw_solver ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_elastic_law.cpp
                                ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_column_quick.cpp
                                ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_periodic.cpp
                                ${CMAKE_CURRENT_SOURCE_DIR}/test_thaw_infinite_slope.cpp)
target_link_libraries(test_thaw_solver PRIVATE GTest::gtest_main casmf_sph casmf_sph_verification)
target_include_directories(test_thaw_solver PRIVATE ${CMAKE_SOURCE_DIR}/sph/src)
target_compile_definitions(test_thaw_solver PRIVATE CASMF_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
set_target_properties(test_thaw_solver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(test_thaw_solver DISCOVERY_TIMEOUT 120 TEST_PREFIX "thaw.")
# Bad input of the law thaw-elastic: exit 3 (the message names the file and the key).
# and of the periodic strips (periodic x, the head along gravity, the fixed-stress split)
foreach(bad thaw_elastic_no_mv thaw_elastic_no_sfcc thaw_elastic_nu_half thaw_elastic_with_E
            periodic_x_boundary periodic_short periodic_length_mismatch head_gravity_g_mismatch
            head_bad_string split_bad)
  add_test(NAME thaw.bad_input.${bad}
           COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:casmf_cli>
                   "-DARGS=sph;${CMAKE_CURRENT_SOURCE_DIR}/bad/${bad}.json;--check" -DEXPECT=3
                   -P ${CMAKE_SOURCE_DIR}/tests/expect_exit.cmake)
endforeach()
