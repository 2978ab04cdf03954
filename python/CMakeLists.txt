# The vehsim Python package: the _vehsim extension (pybind11) beside the pure-Python modules, in
# ${CMAKE_BINARY_DIR}/python/vehsim, for Debian's /usr/bin/python3.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, not whatever python3 a shell finds first
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(VEHSIM_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python)
# NO_EXTRAS: no LTO or stripping, so the module is built with the same flags as the libraries.
pybind11_add_module(vehsim_python MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(vehsim_python PRIVATE vehsim_racers vehsim_render)
set(VEHSIM_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where cmake --install puts the vehsim package, relative to the prefix")
file(RELATIVE_PATH _to_libs ${CMAKE_INSTALL_PREFIX}/${VEHSIM_PYTHON_INSTALL_DIR}/vehsim
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(vehsim_python PROPERTIES OUTPUT_NAME _vehsim CXX_VISIBILITY_PRESET hidden
                                               LIBRARY_OUTPUT_DIRECTORY ${VEHSIM_PYTHON_BUILD_DIR}/vehsim
                                               INSTALL_RPATH "$ORIGIN/${_to_libs}")
set(VEHSIM_PYTHON_SOURCES vehsim/__init__.py vehsim/plot.py vehsim/regression.py)
foreach(f ${VEHSIM_PYTHON_SOURCES})
  configure_file(${f} ${VEHSIM_PYTHON_BUILD_DIR}/${f} COPYONLY)
endforeach()
install(TARGETS vehsim_python LIBRARY DESTINATION ${VEHSIM_PYTHON_INSTALL_DIR}/vehsim)
install(FILES ${VEHSIM_PYTHON_SOURCES} DESTINATION ${VEHSIM_PYTHON_INSTALL_DIR}/vehsim)

if(VEHSIM_BUILD_TESTS)
  # pytest under the build's interpreter; a sanitized build preloads the sanitizer runtime into
  # Python (which is not built with it) and leaves Python's own allocations alone.
  set(_env "PYTHONPATH=${VEHSIM_PYTHON_BUILD_DIR}" "MPLBACKEND=Agg" "VEHSIM_BIN=$<TARGET_FILE:vehsim>"
           "VEHSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(VEHSIM_SANITIZE MATCHES "address")
    # ASan's exception interceptors need libstdc++ loaded when the runtime starts.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE _asan
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE _stdcxx
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _env "LD_PRELOAD=${_asan}:${_stdcxx}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  if(VEHSIM_TEST_EXAMPLES)
    # The installed package, as Debian's Python finds it under a prefix (see tests/: examples.install).
    set(_prefix ${CMAKE_BINARY_DIR}/install-tree)
    set(_installed_env ${_env})
    list(FILTER _installed_env EXCLUDE REGEX "^PYTHONPATH=")
    list(APPEND _installed_env "PYTHONPATH=${_prefix}/${VEHSIM_PYTHON_INSTALL_DIR}")
    add_test(NAME python.installed WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
             COMMAND ${Python3_EXECUTABLE} -c
                     "import vehsim; r = vehsim.race('${PROJECT_SOURCE_DIR}/worlds/dd2438/terrainC.json'); print(vehsim.__file__, r.finished, r.collisions)")
    set_tests_properties(python.installed PROPERTIES ENVIRONMENT "${_installed_env}" LABELS python
                                                     FIXTURES_REQUIRED examples_installed
                                                     PASS_REGULAR_EXPRESSION "install-tree/.*/vehsim/__init__.py True 0")
  endif()
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${_tests})
    get_filename_component(_name ${t} NAME_WE)
    add_test(NAME python.${_name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(python.${_name} PROPERTIES ENVIRONMENT "${_env}" LABELS python TIMEOUT 600)
  endforeach()
endif()
