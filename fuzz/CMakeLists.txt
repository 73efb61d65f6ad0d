# libFuzzer targets (clang only): configure a separate build with
#   CC=clang CXX=clang++ cmake -DTORRT_BUILD_FUZZERS=ON -DTORRT_SANITIZE=ON ...
# The whole library is then built with coverage instrumentation (-fsanitize=fuzzer-no-link).
# scripts/fuzz.sh runs each target for a bounded time on its seed corpus.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TORRT_BUILD_FUZZERS needs clang (CXX=clang++)")
endif()
foreach(name fuzz_map_loader fuzz_config fuzz_trajectory_csv fuzz_las_reader)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE torrt_app_common)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  torrt_set_warnings(${name})
endforeach()
