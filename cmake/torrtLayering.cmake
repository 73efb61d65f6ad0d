# The module layering of libtorrt, enforced on the includes.
#
# Data flows one way (docs/architecture.md): each module may include only itself and the modules
# listed for it below. A header or source file under include/torrt/<m>/ or src/<m>/ that includes
# "torrt/<x>/..." (or, inside src/, "<x>/...") for an <x> not in <m>'s list is an error. The check
# runs at configure time (torrt_check_layering) and again as the ctest `layering`, so an include
# added after configuring fails the suite too:
#   cmake -DTORRT_SOURCE_DIR=. -P cmake/torrtLayering.cmake
cmake_policy(VERSION 3.16)
set(TORRT_MODULES core trajectory map analysis collision planner smoothing dynamics control sim io geo ompl)
set(TORRT_DEPS_core "")
set(TORRT_DEPS_trajectory core)
set(TORRT_DEPS_map core)
set(TORRT_DEPS_analysis core map trajectory)
set(TORRT_DEPS_collision core map analysis)
set(TORRT_DEPS_planner core map collision)
set(TORRT_DEPS_smoothing core map collision trajectory)
set(TORRT_DEPS_dynamics core trajectory)
set(TORRT_DEPS_control core trajectory dynamics)
set(TORRT_DEPS_sim core trajectory dynamics control)
set(TORRT_DEPS_io core map analysis collision planner smoothing trajectory dynamics control sim)
set(TORRT_DEPS_geo core)
set(TORRT_DEPS_ompl core map collision planner)

# Checks every file of every module; fails (FATAL_ERROR) listing each include that runs against
# the table, and any module folder the table does not know.
function(torrt_check_layering source_dir_in)
  get_filename_component(source_dir "${source_dir_in}" ABSOLUTE)
  set(errors "")
  file(GLOB module_dirs LIST_DIRECTORIES true ${source_dir}/include/torrt/* ${source_dir}/src/*)
  foreach(dir ${module_dirs})
    if(NOT IS_DIRECTORY ${dir})
      continue()
    endif()
    get_filename_component(m ${dir} NAME)
    if(NOT m IN_LIST TORRT_MODULES)
      string(APPEND errors "\n  ${dir}: module '${m}' is not in the layering table (cmake/torrtLayering.cmake)")
      continue()
    endif()
    set(allowed ${m} ${TORRT_DEPS_${m}})
    file(GLOB_RECURSE files ${dir}/*.hpp ${dir}/*.h ${dir}/*.cpp)
    foreach(f ${files})
      file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
      foreach(line ${lines})
        if(line MATCHES "#[ \t]*include[ \t]*\"(torrt/)?([a-z_]+)/")
          set(target ${CMAKE_MATCH_2})
          if(target IN_LIST TORRT_MODULES AND NOT target IN_LIST allowed)
            file(RELATIVE_PATH rel ${source_dir} ${f})
            string(STRIP "${line}" inc)
            string(APPEND errors "\n  ${rel}: ${inc} (module '${m}' may include: ${allowed})")
          endif()
        endif()
      endforeach()
    endforeach()
  endforeach()
  if(errors)
    message(FATAL_ERROR "torrt layering: includes against the module order:${errors}")
  endif()
endfunction()

if(CMAKE_SCRIPT_MODE_FILE AND TORRT_SOURCE_DIR)
  torrt_check_layering(${TORRT_SOURCE_DIR})
  message(STATUS "torrt layering: ok")
endif()
