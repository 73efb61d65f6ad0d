# One library. Each module lives in src/<module>/; new .cpp files are picked up automatically.
file(GLOB_RECURSE TORRT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER TORRT_SOURCES EXCLUDE REGEX "/src/ompl/")
add_library(torrt SHARED ${TORRT_SOURCES})
add_library(torrt::torrt ALIAS torrt)
set_target_properties(torrt PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                       EXPORT_NAME torrt)
target_include_directories(torrt
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(torrt PUBLIC Eigen3::Eigen)
# Third-party libraries stay private: none of their headers appear in include/torrt.
target_include_directories(torrt SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(torrt PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(torrt PRIVATE ${PCL_LIBRARIES} ${OCTOMAP_LIBRARIES} Ceres::ceres SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared)
find_package(Threads REQUIRED)
target_link_libraries(torrt PUBLIC Threads::Threads)
torrt_set_warnings(torrt)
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
