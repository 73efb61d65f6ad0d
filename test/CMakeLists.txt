# One GoogleTest binary per module: every directory test/<module>/ with .cpp files becomes
# test_<module>. test/support/ holds oracles and fixtures shared by all of them.
find_package(GTest REQUIRED)
include(GoogleTest)

set(TORRT_DATA_DIR_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/maps" CACHE PATH
    "Real maps for the regression tests (overridden at run time by $TORRT_DATA_DIR)")

file(GLOB TORRT_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(torrt_test_support STATIC ${TORRT_TEST_SUPPORT})
target_link_libraries(torrt_test_support PUBLIC torrt::torrt GTest::gtest)
target_include_directories(torrt_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(torrt_test_support PUBLIC
  TORRT_DATA_DIR_DEFAULT="${TORRT_DATA_DIR_DEFAULT}"
  TORRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TORRT_BINARY_DIR="${PROJECT_BINARY_DIR}")
torrt_set_warnings(torrt_test_support)

file(GLOB TORRT_TEST_MODULES LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${TORRT_TEST_MODULES})
  get_filename_component(module ${dir} NAME)
  if(NOT IS_DIRECTORY ${dir} OR module STREQUAL "support" OR module STREQUAL "consumer")
    continue()
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT srcs)
    continue()
  endif()
  if(module STREQUAL "ompl" AND NOT TARGET torrt_ompl)
    message(STATUS "test/ompl skipped: OMPL not found (install libompl-dev)")
    continue()
  endif()
  add_executable(test_${module} ${srcs})
  target_link_libraries(test_${module} PRIVATE torrt_test_support GTest::gtest_main)
  # Header-only internals (e.g. src/planner/node_index.hpp) are tested directly.
  target_include_directories(test_${module} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  if(module STREQUAL "ompl")
    target_link_libraries(test_${module} PRIVATE torrt_ompl)
  endif()
  if(module STREQUAL "viewer")  # the browser test decodes its screenshots (PNG) with zlib
    find_package(ZLIB)
    if(ZLIB_FOUND)
      target_link_libraries(test_${module} PRIVATE ZLIB::ZLIB)
      target_compile_definitions(test_${module} PRIVATE TORRT_HAVE_ZLIB=1)
    else()
      target_compile_definitions(test_${module} PRIVATE TORRT_HAVE_ZLIB=0)
      message(STATUS "test_viewer: zlib not found, screenshots are not decoded (install zlib1g-dev)")
    endif()
  endif()
  torrt_set_warnings(test_${module})
  if(TARGET torrt_plan)
    add_dependencies(test_${module} torrt_plan)
  endif()
  foreach(app torrt_fly torrt_bench)  # end-to-end tests run the apps: build them first
    if(TARGET ${app})
      add_dependencies(test_${module} ${app})
    endif()
  endforeach()
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# A tiny consumer project built against the installed package (find_package(torrt CONFIG)).
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=${PROJECT_BINARY_DIR}/install_consumer -DSANITIZE=${TORRT_SANITIZE} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)

# The module order (cmake/torrtLayering.cmake) on the includes as they are now, and proof that the
# check fails on an include that runs back up the order.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DTORRT_SOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/torrtLayering.cmake)
add_test(NAME layering_rejects_upward_include
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${PROJECT_BINARY_DIR}/layering_fixture
          -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/upward_include.cmake)
# The exit code is not enough (any CMake error would do): the check's own message must name the
# offending include and the module's allowed list.
set_tests_properties(layering_rejects_upward_include PROPERTIES PASS_REGULAR_EXPRESSION
  "torrt layering: includes against the module order:[\r\n]+ *include/torrt/core/types\\.hpp: #include \"torrt/planner/planner\\.hpp\" \\(module 'core' may include: core\\)")
add_test(NAME umbrella_header COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/umbrella.cmake)
