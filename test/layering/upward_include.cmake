cmake_minimum_required(VERSION 3.16)
# Builds a two-module tree whose core header includes a planner header (an include against the
# module order) and runs the layering check on it: the check must fail with its own message
# (ctest PASS_REGULAR_EXPRESSION in test/CMakeLists.txt).
#   cmake -DSOURCE_DIR=<torrt> -DWORK_DIR=<scratch> -P upward_include.cmake
file(REMOVE_RECURSE ${WORK_DIR})
file(WRITE ${WORK_DIR}/include/torrt/core/types.hpp "#pragma once\n#include \"torrt/planner/planner.hpp\"\n")
file(WRITE ${WORK_DIR}/include/torrt/planner/planner.hpp "#pragma once\n#include \"torrt/core/types.hpp\"\n")
include(${SOURCE_DIR}/cmake/torrtLayering.cmake)
torrt_check_layering(${WORK_DIR})
