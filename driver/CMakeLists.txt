# The element driver: path files, stages, mixed control, and the CVODE reference integration.
file(GLOB CASMF_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(casmf_driver STATIC ${CASMF_DRIVER_SOURCES})
target_include_directories(casmf_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(casmf_driver PUBLIC casmf casmf_json PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
target_compile_definitions(casmf_driver PUBLIC
  CASMF_DRIVER_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
