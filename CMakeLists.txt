cmake_minimum_required(VERSION 3.20)
project(vehsim VERSION 0.2.0 DESCRIPTION "Headless vehicle racing simulator on Bullet" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VEHSIM_BUILD_TESTS "Build the test suite" ON)
option(VEHSIM_BUILD_BENCH "Build the benchmarks" ON)
option(VEHSIM_BUILD_PYTHON "Build the Python package (pybind11)" ON)
# Shared libraries, so that plugins and the vehsim binary share one copy of every library (and
# one racer registry).
option(BUILD_SHARED_LIBS "Build vehsim's libraries as shared libraries" ON)
set(VEHSIM_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
# Fuzz build (clang only): everything instrumented for libFuzzer, the targets of tests/fuzz.
option(VEHSIM_FUZZ "Build the libFuzzer targets (clang)" OFF)

include(GNUInstallDirs)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN")

# Determinism: no fused multiply-add contraction, so results do not depend on the optimiser.
add_compile_options(-Wall -Wextra -ffp-contract=off)
# Shared libraries: let calls inside a library be inlined as in a static build (nothing of
# vehsim is meant to be interposed).
add_compile_options(-fno-semantic-interposition)
if(VEHSIM_SANITIZE)
  add_compile_options(-fsanitize=${VEHSIM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${VEHSIM_SANITIZE})
endif()
if(VEHSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "vehsim: VEHSIM_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)  # ROS map_server YAML files
# netpbm, for map_server's PGM images (Debian's libnetpbm-dev has no CMake or pkg-config file).
find_path(NETPBM_INCLUDE_DIR netpbm/pam.h REQUIRED)
find_library(NETPBM_LIBRARY netpbm REQUIRED)
add_library(netpbm UNKNOWN IMPORTED)
set_target_properties(netpbm PROPERTIES IMPORTED_LOCATION ${NETPBM_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES
                                                                           ${NETPBM_INCLUDE_DIR})
# Double-precision Bullet, so the drone's physics matches the course's update to rounding.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

# One library per folder: vehsim_<name>, vehsim::<name> to users, headers under include/vehsim/<name>.
function(vehsim_library name)
  add_library(vehsim_${name} ${ARGN})
  add_library(vehsim::${name} ALIAS vehsim_${name})
  target_include_directories(vehsim_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(vehsim_${name} PROPERTIES EXPORT_NAME ${name} VERSION ${PROJECT_VERSION}
                                                  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  install(TARGETS vehsim_${name} EXPORT vehsimTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(core)
if(VEHSIM_SANITIZE)
  # Whatever links a sanitized vehsim must load the sanitizer runtime first.
  target_link_options(vehsim_core INTERFACE -fsanitize=${VEHSIM_SANITIZE})
endif()
add_subdirectory(worlds)
add_subdirectory(planners)
add_subdirectory(controllers)
add_subdirectory(vehicles)
add_subdirectory(sim)
add_subdirectory(racers)
add_subdirectory(render)
add_subdirectory(sweeps)
add_subdirectory(apps)

# vehsim::vehsim: everything a plugin or a program of its own needs.
add_library(vehsim_umbrella INTERFACE)
add_library(vehsim::vehsim ALIAS vehsim_umbrella)
target_link_libraries(vehsim_umbrella INTERFACE vehsim_racers vehsim_sweeps vehsim_sim vehsim_render)
set_target_properties(vehsim_umbrella PROPERTIES EXPORT_NAME vehsim)
install(TARGETS vehsim_umbrella EXPORT vehsimTargets)

include(CMakePackageConfigHelpers)
set(VEHSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vehsim)
install(EXPORT vehsimTargets NAMESPACE vehsim:: DESTINATION ${VEHSIM_CMAKE_DIR})
configure_package_config_file(cmake/vehsimConfig.cmake.in ${CMAKE_BINARY_DIR}/vehsimConfig.cmake
                              INSTALL_DESTINATION ${VEHSIM_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/vehsimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/vehsimConfig.cmake ${CMAKE_BINARY_DIR}/vehsimConfigVersion.cmake
        DESTINATION ${VEHSIM_CMAKE_DIR})

# The public headers' reference (Doxygen, Debian's doxygen): `cmake --build build --target docs`.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(VEHSIM_DOCS_OUT ${CMAKE_BINARY_DIR}/docs)
  set(VEHSIM_DOCS_INPUT "")
  set(VEHSIM_DOCS_INCLUDE_ROOTS "")
  foreach(dir core worlds planners controllers vehicles sim racers render sweeps)
    string(APPEND VEHSIM_DOCS_INPUT " ${PROJECT_SOURCE_DIR}/${dir}/include")
    string(APPEND VEHSIM_DOCS_INCLUDE_ROOTS " ${PROJECT_SOURCE_DIR}/${dir}/include")
  endforeach()
  configure_file(docs/Doxyfile.in ${CMAKE_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(docs COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_BINARY_DIR}/Doxyfile
                    WORKING_DIRECTORY ${CMAKE_BINARY_DIR} COMMENT "The headers' reference in ${VEHSIM_DOCS_OUT}/html"
                    VERBATIM)
endif()

if(VEHSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VEHSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(VEHSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(VEHSIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

