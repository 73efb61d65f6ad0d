# libtorrt: one object library per module (src/<module>/*.cpp; new files are picked up), linked
# into the one shared library torrt::torrt. Each module sees only the third-party headers it uses,
# and cmake/torrtLayering.cmake checks that its includes follow the module order.
include(${PROJECT_SOURCE_DIR}/cmake/torrtLayering.cmake)
torrt_check_layering(${PROJECT_SOURCE_DIR})

# Third-party headers per module (all of them private to the library).
set(TORRT_THIRD_PARTY_map PCL)
set(TORRT_THIRD_PARTY_io PCL)
set(TORRT_THIRD_PARTY_collision OCTOMAP)
set(TORRT_THIRD_PARTY_smoothing CERES)
set(TORRT_THIRD_PARTY_sim SUNDIALS)
set(TORRT_THIRD_PARTY_geo PROJ)

set(TORRT_MODULE_OBJECTS "")
foreach(m ${TORRT_MODULES})
  if(m STREQUAL "ompl")
    continue()  # a separate library, below
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/*.cpp)
  if(NOT srcs)
    continue()
  endif()
  add_library(torrt_${m} OBJECT ${srcs})
  target_include_directories(torrt_${m}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(torrt_${m} PUBLIC Eigen3::Eigen)
  if(TORRT_THIRD_PARTY_${m} STREQUAL "PCL")
    target_include_directories(torrt_${m} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(torrt_${m} PRIVATE ${PCL_DEFINITIONS})
  elseif(TORRT_THIRD_PARTY_${m} STREQUAL "OCTOMAP")
    target_include_directories(torrt_${m} SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  elseif(TORRT_THIRD_PARTY_${m} STREQUAL "CERES")
    target_link_libraries(torrt_${m} PRIVATE Ceres::ceres)
  elseif(TORRT_THIRD_PARTY_${m} STREQUAL "SUNDIALS")
    target_link_libraries(torrt_${m} PRIVATE SUNDIALS::cvode_shared)
  elseif(TORRT_THIRD_PARTY_${m} STREQUAL "PROJ")
    target_link_libraries(torrt_${m} PRIVATE PROJ::proj nlohmann_json::nlohmann_json)
  endif()
  set_target_properties(torrt_${m} PROPERTIES TORRT_MODULE_DEPS "${TORRT_DEPS_${m}}")
  torrt_set_warnings(torrt_${m})
  list(APPEND TORRT_MODULE_OBJECTS $<TARGET_OBJECTS:torrt_${m}>)
endforeach()
include(${PROJECT_SOURCE_DIR}/cmake/torrtSceneHtmlAssets.cmake)

add_library(torrt SHARED ${TORRT_MODULE_OBJECTS})
add_library(torrt::torrt ALIAS torrt)
set_target_properties(torrt PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                       EXPORT_NAME torrt LINKER_LANGUAGE CXX)
target_include_directories(torrt
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(torrt PUBLIC Eigen3::Eigen)
# Every symbol the library uses must resolve when it is linked, not when a program loads it (a
# template instantiated nowhere in the library would otherwise be taken from whichever shared
# library happens to export it). Not in instrumented builds, whose runtime the program brings.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT TORRT_SANITIZE AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  target_link_options(torrt PRIVATE -Wl,--no-undefined)
endif()
# PCL's components the library calls: common and the kd-tree. Not io (torrt reads its formats
# itself; PCL's io would bring VTK and some eighty shared libraries into every process start), and
# not filters (with sample_consensus and search, ~45,000 symbol relocations: half of a process
# start; the outlier filter is torrt's own, on the kd-tree).
set(TORRT_PCL_LIBRARIES ${PCL_COMMON_LIBRARIES} ${PCL_KDTREE_LIBRARIES})
if(TARGET FLANN::FLANN)
  list(APPEND TORRT_PCL_LIBRARIES FLANN::FLANN)
endif()
target_link_libraries(torrt PRIVATE ${TORRT_PCL_LIBRARIES} ${OCTOMAP_LIBRARIES} Ceres::ceres SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared PROJ::proj)
find_package(Threads REQUIRED)
target_link_libraries(torrt PUBLIC Threads::Threads)
install(TARGETS torrt EXPORT torrtTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The OMPL adaptor: a separate library so that the core never depends on OMPL. Its public header
# (include/torrt/ompl/) includes OMPL's own headers by necessity.
file(GLOB TORRT_OMPL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ompl/*.cpp)
if(ompl_FOUND AND TORRT_OMPL_SOURCES)
  add_library(torrt_ompl SHARED ${TORRT_OMPL_SOURCES})
  add_library(torrt::torrt_ompl ALIAS torrt_ompl)
  set_target_properties(torrt_ompl PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                              EXPORT_NAME torrt_ompl)
  target_include_directories(torrt_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
  target_include_directories(torrt_ompl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(torrt_ompl PUBLIC torrt ${OMPL_LIBRARIES})
  torrt_set_warnings(torrt_ompl)
  install(TARGETS torrt_ompl EXPORT torrtTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
