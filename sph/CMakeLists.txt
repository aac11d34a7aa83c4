# The SPH room. The solver (casmf_sph) is in rooms by concern under src/: core (the model, the
# sparse solve), geometry (particles from the scene), thermal, hydraulic, mechanics, time (the
# step planner and the time loop), scene_io (scene and checkpoint files, the only JSON readers)
# and output (CSV, VTU, summary.json). The reference solutions and the comparisons with them
# (closed forms, finite-volume references, SPH against the stress-path driver) are a separate
# target, casmf_sph_verification, linked by the app and the tests but not by the solver.
# docs/sph-map.md is the newcomer's map.
file(GLOB_RECURSE CASMF_SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(casmf_sph STATIC ${CASMF_SPH_SOURCES})
target_include_directories(casmf_sph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(casmf_sph PUBLIC casmf casmf_json Eigen3::Eigen OpenMP::OpenMP_CXX
                      PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                              SUNDIALS::sunlinsolspgmr_shared)
target_compile_definitions(casmf_sph PUBLIC CASMF_SPH_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")

file(GLOB CASMF_SPH_VERIFICATION_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/verification/src/*.cpp)
add_library(casmf_sph_verification STATIC ${CASMF_SPH_VERIFICATION_SOURCES})
target_include_directories(casmf_sph_verification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/verification/include)
target_link_libraries(casmf_sph_verification PUBLIC casmf_sph casmf_driver casmf_json)
