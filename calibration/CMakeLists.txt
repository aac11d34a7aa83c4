# Calibration: residuals from driver runs handed to Ceres Solver (bounded trust-region least
# squares with robust losses).
find_package(Ceres REQUIRED)
file(GLOB CASMF_CALIBRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(casmf_calibration STATIC ${CASMF_CALIBRATION_SOURCES})
target_include_directories(casmf_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(casmf_calibration PUBLIC casmf_driver casmf casmf_json Ceres::ceres Threads::Threads)
target_compile_definitions(casmf_calibration PRIVATE
  CASMF_CALIBRATION_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
