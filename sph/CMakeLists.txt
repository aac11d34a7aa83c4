# The SPH room: particles, neighbour search, operators, physics kernels, boundaries, time
# integration, scenes and outputs.
file(GLOB CASMF_SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(casmf_sph STATIC ${CASMF_SPH_SOURCES})
target_include_directories(casmf_sph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(casmf_sph PUBLIC casmf casmf_json Eigen3::Eigen OpenMP::OpenMP_CXX
                      PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                              SUNDIALS::sunlinsolspgmr_shared)
target_compile_definitions(casmf_sph PUBLIC CASMF_SPH_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
