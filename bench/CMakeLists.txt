# Each bench/*.cpp becomes one executable. Build with -DTORRT_BUILD_BENCHMARKS=ON.
find_package(benchmark REQUIRED)
file(GLOB TORRT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${TORRT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE torrt::torrt benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE TORRT_DATA_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/../shared/maps")
  torrt_set_warnings(${name})
endforeach()
# bench_scale measures PCL's own loader and kd-tree beside torrt_plan (the baseline users write).
target_include_directories(bench_scale SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_scale PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(bench_scale PRIVATE ${PCL_LIBRARIES})
