cmake_minimum_required(VERSION 3.16)
project(torrt VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Target-oriented 3D path planning for UAVs on point-cloud maps")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TORRT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TORRT_BUILD_APPS "Build torrt_plan, torrt_fly, torrt_bench" ON)
option(TORRT_BUILD_BENCHMARKS "Build the benchmarks in bench/" OFF)
option(TORRT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(TORRT_SANITIZE "Build with ASan + UBSan" OFF)
option(TORRT_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang)" OFF)
option(TORRT_BUILD_PYTHON "Build the Python bindings in python/ (pybind11, numpy)" ON)

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
include(cmake/torrtWarnings.cmake)
include(cmake/torrtSanitizers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Debian's VTK (pulled in by PCL's io component) links VTK::mpi against MPI::MPI_C, which may be
# absent when MPI is not installed.
find_package(MPI QUIET COMPONENTS C)
if(NOT TARGET MPI::MPI_C)
  # We never call VTK; an empty stand-in satisfies the imported target's link interface.
  add_library(MPI::MPI_C INTERFACE IMPORTED)
endif()
# The PCL components torrt uses (io only for bench_scale's PCL baseline; libtorrt does not link it).
find_package(PCL 1.10 REQUIRED COMPONENTS common io kdtree)
find_package(octomap REQUIRED)
find_package(Ceres REQUIRED)
find_package(SUNDIALS REQUIRED CONFIG)
# geo: CRS transforms (PROJ) and the GeoJSON geofence reader (nlohmann-json, header only).
find_package(PROJ CONFIG REQUIRED)
find_package(nlohmann_json 3.2 CONFIG REQUIRED)

# Optional: OMPL 1.5 for the torrt_ompl adaptor library and torrt_bench's comparisons.
option(TORRT_WITH_OMPL "Build the OMPL adaptor (torrt::torrt_ompl) if OMPL is found" ON)
if(TORRT_WITH_OMPL)
  find_package(ompl QUIET)
endif()

add_subdirectory(src)
if(TORRT_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(TORRT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(TORRT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(TORRT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(TORRT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# ---- install + package config -------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/torrt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT torrtTargets NAMESPACE torrt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/torrt)
configure_package_config_file(cmake/torrtConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/torrtConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/torrt)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/torrtConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/torrtConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/torrtConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/torrt)
