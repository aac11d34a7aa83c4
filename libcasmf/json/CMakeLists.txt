# casmf_json: the thin JSON layer on top of libcasmf (material files, checked readers, atomic
# outputs and provenance). Everything above libcasmf uses it; libcasmf itself does not.
add_library(casmf_json src/json_reader.cpp src/material.cpp src/output.cpp src/plot.cpp)
target_include_directories(casmf_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(casmf_json PUBLIC casmf nlohmann_json::nlohmann_json)
target_compile_definitions(casmf_json PRIVATE
  CASMF_GIT_COMMIT="${CASMF_GIT_COMMIT}" CASMF_VERSION="${PROJECT_VERSION}"
  CASMF_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
