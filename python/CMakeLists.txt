# The Python bindings: the extension torrt._torrt (pybind11) and the package torrt, laid out in
# ${PROJECT_BINARY_DIR}/python so that PYTHONPATH=build/python imports them, and installed by
# `cmake --install` into the interpreter's site-packages under the install prefix.
#
# The interpreter is Debian's /usr/bin/python3 unless Python3_EXECUTABLE says otherwise: a python3
# earlier on PATH may be another interpreter (pyenv, conda) without numpy or pybind11's headers.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the bindings are built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)  # else pybind11 would look for an interpreter of its own
  find_package(pybind11 2.6 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "TORRT_BUILD_PYTHON needs, for ${Python3_EXECUTABLE}, its headers, numpy and "
          "pybind11 (Debian: apt-get install python3-dev python3-numpy pybind11-dev; "
          "scripts/install-deps.sh installs them); or configure with -DTORRT_BUILD_PYTHON=OFF. "
          "Found: Python3 ${Python3_FOUND} (NumPy ${Python3_NumPy_FOUND}), pybind11 ${pybind11_FOUND}")
endif()
if(TORRT_BUILD_TESTS)
  # The tests need pytest in the same interpreter: fail here, loudly, rather than skip them.
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE torrt_py_rc OUTPUT_QUIET ERROR_VARIABLE torrt_py_err)
  if(torrt_py_rc)
    message(FATAL_ERROR "TORRT_BUILD_PYTHON with TORRT_BUILD_TESTS needs pytest and numpy for "
            "${Python3_EXECUTABLE} (Debian: apt-get install python3-pytest python3-numpy; "
            "scripts/install-deps.sh installs them), or configure with -DTORRT_BUILD_PYTHON=OFF:\n"
            "${torrt_py_err}")
  endif()
endif()

# Where `cmake --install` puts the package: the interpreter's platlib relative to its prefix
# (Debian: lib/python3.X/dist-packages, on sys.path for the prefix /usr/local).
if(NOT DEFINED TORRT_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import os, sysconfig; s = sysconfig.get_default_scheme(); p = sysconfig.get_config_var('prefix'); p = os.path.join(p, 'local') if s == 'posix_local' else p; print(os.path.relpath(sysconfig.get_path('platlib', s), p))"
    OUTPUT_VARIABLE torrt_py_site OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE torrt_py_rc)
  if(torrt_py_rc OR torrt_py_site STREQUAL "")
    message(FATAL_ERROR "could not ask ${Python3_EXECUTABLE} for its site-packages directory")
  endif()
  set(TORRT_PYTHON_INSTALL_DIR "${torrt_py_site}" CACHE STRING
      "Install directory of the torrt Python package, relative to CMAKE_INSTALL_PREFIX")
endif()
message(STATUS "torrt Python bindings: ${Python3_EXECUTABLE} (${Python3_VERSION}), installed into "
        "<prefix>/${TORRT_PYTHON_INSTALL_DIR}/torrt")

set(TORRT_PY_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/torrt)
pybind11_add_module(torrt_python MODULE torrt_module.cpp pipeline.cpp flight.cpp bind_map_plan.cpp bind_flight.cpp)
target_link_libraries(torrt_python PRIVATE torrt::torrt)
torrt_set_warnings(torrt_python)
# The library's install RPATH is relative to the package directory, so the installed module finds
# the installed libtorrt; in the build tree CMake's build RPATH points at build/src.
if(IS_ABSOLUTE "${TORRT_PYTHON_INSTALL_DIR}")
  set(torrt_py_rpath "${CMAKE_INSTALL_FULL_LIBDIR}")
else()
  file(RELATIVE_PATH torrt_py_rel "/prefix/${TORRT_PYTHON_INSTALL_DIR}/torrt" "/prefix/${CMAKE_INSTALL_LIBDIR}")
  set(torrt_py_rpath "$ORIGIN/${torrt_py_rel}")
endif()
set_target_properties(torrt_python PROPERTIES
  OUTPUT_NAME _torrt
  LIBRARY_OUTPUT_DIRECTORY ${TORRT_PY_PACKAGE_DIR}
  INSTALL_RPATH "${torrt_py_rpath}")

# The pure-Python part of the package, copied next to the extension at build time.
set(TORRT_PY_FILES __init__.py __init__.pyi py.typed)
set(torrt_py_outputs "")
foreach(f ${TORRT_PY_FILES})
  add_custom_command(OUTPUT ${TORRT_PY_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/torrt/${f} ${TORRT_PY_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/torrt/${f} VERBATIM)
  list(APPEND torrt_py_outputs ${TORRT_PY_PACKAGE_DIR}/${f})
endforeach()
add_custom_target(torrt_python_files ALL DEPENDS ${torrt_py_outputs})
add_dependencies(torrt_python torrt_python_files)

install(TARGETS torrt_python LIBRARY DESTINATION ${TORRT_PYTHON_INSTALL_DIR}/torrt)
foreach(f ${TORRT_PY_FILES})
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/torrt/${f} DESTINATION ${TORRT_PYTHON_INSTALL_DIR}/torrt)
endforeach()

if(TORRT_BUILD_TESTS)
  # pytest in Debian's interpreter on build/python; torrt_plan's path for the comparisons.
  set(torrt_py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1"
                   "TORRT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                   "TORRT_BINARY_DIR=${PROJECT_BINARY_DIR}" "TORRT_PYTHON_INSTALL_DIR=${TORRT_PYTHON_INSTALL_DIR}"
                   "TORRT_CMAKE=${CMAKE_COMMAND}")
  add_test(NAME python_pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  if(TARGET torrt_plan)
    list(APPEND torrt_py_env "TORRT_PLAN=$<TARGET_FILE:torrt_plan>")
    add_dependencies(torrt_python torrt_plan)  # the comparison tests run it
  else()
    list(APPEND torrt_py_env "TORRT_PLAN_MISSING=TORRT_BUILD_APPS is OFF")
  endif()
  set_tests_properties(python_pytest PROPERTIES ENVIRONMENT "${torrt_py_env}" TIMEOUT 600)
endif()
