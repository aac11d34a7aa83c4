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

# An out-of-tree consumer built against the installed library (find_package(casmf)).
add_test(NAME install.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
                 -DWORK=${CMAKE_BINARY_DIR}/install_test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)
