# Tests mirror the rooms: tests/<room>/*.cpp become one GoogleTest executable per room.
include(GoogleTest)

set(CASMF_TEST_LIBS_libcasmf casmf casmf_json)
set(CASMF_TEST_LIBS_driver casmf casmf_json casmf_driver)
set(CASMF_TEST_LIBS_calibration casmf casmf_json casmf_driver casmf_calibration)
set(CASMF_TEST_LIBS_sph casmf casmf_json casmf_sph casmf_sph_verification)

foreach(room libcasmf driver calibration sph)
  file(GLOB room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*.cpp)
  if(room_sources)
    add_executable(test_${room} ${room_sources})
    target_link_libraries(test_${room} PRIVATE GTest::gtest_main ${CASMF_TEST_LIBS_${room}}
                                               OpenMP::OpenMP_CXX)
    target_compile_definitions(test_${room} PRIVATE
      CASMF_DATA_DIR="${CMAKE_SOURCE_DIR}/data" CASMF_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
    set_target_properties(test_${room} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    gtest_discover_tests(test_${room} DISCOVERY_TIMEOUT 120 TEST_PREFIX "${room}.")
  endif()
endforeach()

# The report of `casmf reproduce` / `casmf verify` (app/case_report.hpp), and one real run of
# it read back with Python's csv module.
add_executable(test_app app/test_case_report.cpp)
target_link_libraries(test_app PRIVATE GTest::gtest_main casmf_report)
set_target_properties(test_app PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(test_app DISCOVERY_TIMEOUT 120 TEST_PREFIX "app.")
# The bench scenes of data/bench as the benches load and size them (app/bench_scene.hpp).
add_executable(test_bench_scenes app/test_bench_scenes.cpp ${CMAKE_SOURCE_DIR}/app/bench_scene.cpp
                                 ${CMAKE_SOURCE_DIR}/app/cli.cpp)
target_include_directories(test_bench_scenes PRIVATE ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(test_bench_scenes PRIVATE GTest::gtest_main casmf_sph casmf_json OpenMP::OpenMP_CXX)
target_compile_definitions(test_bench_scenes PRIVATE CASMF_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
set_target_properties(test_bench_scenes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(test_bench_scenes DISCOVERY_TIMEOUT 120 TEST_PREFIX "app.")
add_test(NAME app.reproduce_library_demo_reads_back
         COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:casmf_cli> -DONLY=library_demo
                 -DDIR=${CMAKE_BINARY_DIR}/test_out/reproduce_library_demo
                 -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/app
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/app/run_report_check.cmake)
add_test(NAME app.read_probes_every_form
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/app/check_read_probes.py
                 ${CMAKE_SOURCE_DIR}/sph/scripts)

# Every shipped scene: `casmf sph --check` (loads it, builds the model, measures a few steps);
# the short ones also run to their end (a run-away or a missed end exits non-zero). The long
# scenes (slopes, consolidation columns, simple shear) only --check: `casmf reproduce` and the
# docs run them.
set(CASMF_SHORT_SCENES conduction_lambda1 conduction_exp4T advection_diffusion_pe028
    advection_diffusion_pe05 advection_diffusion_pe12 advection_diffusion_pe200
    advection_diffusion_pe200_unstabilised neumann_freezing freezing_column slope_tiny)
file(GLOB CASMF_SHIPPED_SCENES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/scenes/*.json)
foreach(scene_file ${CASMF_SHIPPED_SCENES})
  get_filename_component(scene ${scene_file} NAME_WE)
  add_test(NAME scenes.check.${scene}
           COMMAND casmf_cli sph ${scene_file} --check --threads 1
                   --out ${CMAKE_BINARY_DIR}/test_out/scenes_check/${scene})
endforeach()
foreach(scene ${CASMF_SHORT_SCENES})
  add_test(NAME scenes.run.${scene}
           COMMAND casmf_cli sph ${CMAKE_SOURCE_DIR}/data/scenes/${scene}.json --threads 1
                   --out ${CMAKE_BINARY_DIR}/test_out/scenes_run/${scene})
endforeach()

# The command line: help, unknown commands and options.
add_test(NAME cli.help COMMAND casmf_cli --help)
add_test(NAME cli.unknown_command COMMAND casmf_cli frobnicate)
set_tests_properties(cli.unknown_command PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.unknown_command_exit_code
         COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:casmf_cli> -DARGS=frobnicate -DEXPECT=2
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.unknown_option_exit_code
         COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:casmf_cli> "-DARGS=reproduce;--bogus"
                 -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
# A number option that is not a number is a usage error (exit 2), not a failed run.
add_test(NAME cli.bad_number_exit_code
         COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:casmf_cli> "-DARGS=bench;sph;--seconds;1.0x"
                 -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.bad_integer_exit_code
         COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:casmf_cli> "-DARGS=bench;thm;--steps;ten"
                 -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)

# An out-of-tree consumer built against the installed library (find_package(casmf)).
add_test(NAME install.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
                 -DWORK=${CMAKE_BINARY_DIR}/install_test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)

# The thaw-mechanism closed forms (docs/thaw-mechanism.md), in casmf_sph_verification.
add_subdirectory(thaw)
# The C interface and the UMAT (tests/interfaces).
if(TARGET casmf_c)
  add_subdirectory(interfaces)
endif()
