# The casmf executable. Each room contributes app/cmd_*.cpp files that register subcommands,
# bench targets and reproduce/verify cases; they are compiled into the executable directly so
# that their static registrations are kept.
file(GLOB CASMF_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# The report of `casmf reproduce` / `casmf verify` (also linked by tests/app).
add_library(casmf_report STATIC case_report.cpp report_figures.cpp report_pages.cpp)
target_include_directories(casmf_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(casmf_cli main.cpp cli.cpp cases_table.cpp bench_scene.cpp verify_scene.cpp ${CASMF_COMMAND_SOURCES})
set_target_properties(casmf_cli PROPERTIES OUTPUT_NAME casmf)
target_include_directories(casmf_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(casmf_cli PRIVATE casmf_report casmf casmf_json casmf_driver casmf_calibration casmf_sph
                                        casmf_sph_verification
                                        OpenMP::OpenMP_CXX)
target_compile_definitions(casmf_cli PRIVATE CASMF_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
                                             CASMF_VERSION_STRING="${PROJECT_VERSION}"
                                             CASMF_APP_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
