find_package(GTest REQUIRED)
include(GoogleTest)

set(VEHSIM_TEST_WORLDS "${PROJECT_SOURCE_DIR}/worlds/dd2438")
set(VEHSIM_TEST_CORPUS "${PROJECT_SOURCE_DIR}/../shared/corpus")

# The headers every test program includes are precompiled once (for test_core, reused by the
# others), so that a fresh clone's test build is quick.
set(VEHSIM_TEST_PCH_HEADERS <gtest/gtest.h> <Eigen/Core> <nlohmann/json.hpp> <string> <vector> <filesystem>)

# vehsim_test(NAME LIBS lib... SOURCES file...): one test program for one library, linked with
# only what that library needs.
function(vehsim_test name)
  cmake_parse_arguments(T "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
                                        Eigen3::Eigen)
  get_property(owner GLOBAL PROPERTY VEHSIM_TEST_PCH_OWNER)
  if(owner)
    target_precompile_headers(${name} REUSE_FROM ${owner})
  else()
    target_precompile_headers(${name} PRIVATE ${VEHSIM_TEST_PCH_HEADERS})
    set_property(GLOBAL PROPERTY VEHSIM_TEST_PCH_OWNER ${name})
  endif()
  target_compile_definitions(${name} PRIVATE VEHSIM_TEST_WORLDS="${VEHSIM_TEST_WORLDS}"
                                             VEHSIM_TEST_CORPUS="${VEHSIM_TEST_CORPUS}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS unit)
endfunction()

vehsim_test(test_core LIBS vehsim_core SOURCES test_core.cpp)
vehsim_test(test_worlds LIBS vehsim_worlds SOURCES test_worlds.cpp)
vehsim_test(test_clearance LIBS vehsim_worlds SOURCES test_clearance.cpp)
vehsim_test(test_planners LIBS vehsim_planners SOURCES test_planners.cpp)
vehsim_test(test_exact_flight LIBS vehsim_planners SOURCES test_exact_flight.cpp)
vehsim_test(test_min_time_drive LIBS vehsim_planners SOURCES test_min_time_drive.cpp)
vehsim_test(test_hybrid_a_star LIBS vehsim_planners SOURCES test_hybrid_a_star.cpp)
vehsim_test(test_controllers LIBS vehsim_controllers vehsim_planners SOURCES test_controllers.cpp)
vehsim_test(test_drone_race LIBS vehsim_racers SOURCES test_drone_race.cpp)
vehsim_test(test_car LIBS vehsim_racers SOURCES test_car.cpp)
vehsim_test(test_simulation LIBS vehsim_racers nlohmann_json::nlohmann_json SOURCES test_simulation.cpp)
vehsim_test(test_heightfield LIBS vehsim_racers PNG::PNG SOURCES test_heightfield.cpp)
vehsim_test(test_hill_races LIBS vehsim_racers SOURCES test_hill_races.cpp)
vehsim_test(test_rough_ground LIBS vehsim_racers SOURCES test_rough_ground.cpp)
vehsim_test(test_sweep LIBS vehsim_racers vehsim_sweeps SOURCES test_sweep.cpp)
vehsim_test(test_render LIBS vehsim_racers vehsim_render SOURCES test_render.cpp)
vehsim_test(test_properties LIBS vehsim_racers vehsim_render SOURCES test_properties.cpp)
vehsim_test(test_bounds LIBS vehsim_racers SOURCES test_bounds.cpp)
target_compile_definitions(test_bounds PRIVATE VEHSIM_BIN="$<TARGET_FILE:vehsim>"
                                               VEHSIM_TEST_PLUGIN_DIR="$<TARGET_FILE_DIR:vehsim_test_good_plugin>")
add_dependencies(test_bounds vehsim vehsim_test_good_plugin)
vehsim_test(test_track LIBS vehsim_worlds SOURCES test_track.cpp)
vehsim_test(test_circuits LIBS vehsim_racers SOURCES test_circuits.cpp)
vehsim_test(test_qss LIBS vehsim_planners SOURCES test_qss.cpp)
vehsim_test(test_ros_map LIBS vehsim_worlds PNG::PNG SOURCES test_ros_map.cpp)
target_compile_definitions(test_ros_map PRIVATE VEHSIM_BIN="$<TARGET_FILE:vehsim>")
add_dependencies(test_ros_map vehsim)
vehsim_test(test_video LIBS vehsim_render SOURCES test_video.cpp)
target_compile_definitions(test_video PRIVATE VEHSIM_BIN="$<TARGET_FILE:vehsim>")
add_dependencies(test_video vehsim)
vehsim_test(test_cli LIBS vehsim_worlds nlohmann_json::nlohmann_json SOURCES test_cli.cpp)
vehsim_test(test_hardening LIBS vehsim_worlds SOURCES test_hardening.cpp)
find_package(SQLite3 REQUIRED)
vehsim_test(test_lap_db LIBS vehsim_worlds nlohmann_json::nlohmann_json SQLite::SQLite3 SOURCES test_lap_db.cpp)
target_compile_definitions(test_lap_db PRIVATE VEHSIM_BIN="$<TARGET_FILE:vehsim>")
add_dependencies(test_lap_db vehsim)
target_compile_definitions(test_hardening PRIVATE VEHSIM_BIN="$<TARGET_FILE:vehsim>")
if(VEHSIM_SANITIZE)
  target_compile_definitions(test_hardening PRIVATE VEHSIM_SANITIZED)
endif()
target_compile_definitions(test_cli PRIVATE VEHSIM_BIN="$<TARGET_FILE:vehsim>"
                                            VEHSIM_TEST_PLUGIN_DIR="$<TARGET_FILE_DIR:vehsim_test_good_plugin>")
add_dependencies(test_cli vehsim vehsim_test_good_plugin vehsim_test_no_entry_plugin vehsim_test_old_abi_plugin)

# Plugins for the plugin tests: a good one, one without entry points, one for another ABI, one
# that registers a taken name.
foreach(p good no_entry old_abi clash evil)
  add_library(vehsim_test_${p}_plugin MODULE plugins/${p}_plugin.cpp)
  set_target_properties(vehsim_test_${p}_plugin PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY
                                                           ${CMAKE_BINARY_DIR}/test_plugins)
endforeach()
target_link_libraries(vehsim_test_good_plugin PRIVATE vehsim::vehsim)
target_link_libraries(vehsim_test_clash_plugin PRIVATE vehsim::vehsim)
target_link_libraries(vehsim_test_evil_plugin PRIVATE vehsim::vehsim)
target_link_libraries(vehsim_test_old_abi_plugin PRIVATE vehsim::sim)
vehsim_test(test_plugins LIBS vehsim_racers SOURCES test_plugins.cpp)
vehsim_test(test_racer_api LIBS vehsim_racers SOURCES test_racer_api.cpp)
vehsim_test(test_misbehaviour LIBS vehsim_worlds nlohmann_json::nlohmann_json SOURCES test_misbehaviour.cpp)
target_compile_definitions(test_misbehaviour PRIVATE VEHSIM_BIN="$<TARGET_FILE:vehsim>"
                                                     VEHSIM_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test_plugins")
add_dependencies(test_misbehaviour vehsim vehsim_test_evil_plugin)
vehsim_test(test_limits LIBS vehsim_worlds nlohmann_json::nlohmann_json SOURCES test_limits.cpp)
target_compile_definitions(test_limits PRIVATE VEHSIM_BIN="$<TARGET_FILE:vehsim>"
                                               VEHSIM_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test_plugins")
if(VEHSIM_SANITIZE)
  target_compile_definitions(test_limits PRIVATE VEHSIM_SANITIZED)
endif()
add_dependencies(test_limits vehsim vehsim_test_evil_plugin)
target_compile_definitions(test_plugins PRIVATE VEHSIM_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test_plugins")
add_dependencies(test_plugins vehsim_test_good_plugin vehsim_test_no_entry_plugin vehsim_test_old_abi_plugin
                 vehsim_test_clash_plugin)

# OMPL is only a test oracle (Debian libompl-dev, installed by .ci/install-deps).
find_package(ompl QUIET)
vehsim_test(test_reeds_shepp LIBS vehsim_planners SOURCES test_reeds_shepp.cpp)
if(ompl_FOUND OR OMPL_FOUND)
  target_include_directories(test_reeds_shepp SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(test_reeds_shepp PRIVATE ${OMPL_LIBRARIES})
  target_compile_definitions(test_reeds_shepp PRIVATE VEHSIM_HAVE_OMPL=1)
else()
  message(WARNING "OMPL not found: Reeds-Shepp lengths are tested without the OMPL oracle")
endif()

# Lap-time regression suite: one CTest test per world and vehicle, against the checked-in
# baseline. Refresh it on purpose with `vehsim race --write-baseline tests/regression/laptimes.json`.
set(VEHSIM_BASELINE "${CMAKE_CURRENT_SOURCE_DIR}/regression/laptimes.json")
foreach(world terrainA terrainB terrainC terrainD terrainE limits terrainA_hills wm_hills rough Monza Suzuka Norisring)
  foreach(vehicle drone car)
    add_test(NAME regression.${world}.${vehicle}
             COMMAND vehsim race --vehicle ${vehicle} --only ${world} --check ${VEHSIM_BASELINE})
    set_tests_properties(regression.${world}.${vehicle} PROPERTIES LABELS regression TIMEOUT 300)
  endforeach()
endforeach()

# examples/ against the installed tree, as a user builds them: install this build, configure and
# build examples/ with find_package(vehsim), list and race its racers with the installed vehsim,
# under their own lap-time baseline, and run its step-loop program.
option(VEHSIM_TEST_EXAMPLES "Build examples/ against an installed vehsim and race them" ON)
if(VEHSIM_TEST_EXAMPLES)
  set(prefix ${CMAKE_BINARY_DIR}/install-tree)
  set(ex ${CMAKE_BINARY_DIR}/examples)
  add_test(NAME examples.install COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${prefix})
  add_test(NAME examples.configure
           COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/examples -B ${ex} -DCMAKE_PREFIX_PATH=${prefix}
                   -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
  add_test(NAME examples.build COMMAND ${CMAKE_COMMAND} --build ${ex} -j 2)
  set_tests_properties(examples.install PROPERTIES FIXTURES_SETUP examples_installed)
  set_tests_properties(examples.configure PROPERTIES FIXTURES_SETUP examples_configured
                                                     FIXTURES_REQUIRED examples_installed)
  set_tests_properties(examples.build PROPERTIES FIXTURES_SETUP examples_built FIXTURES_REQUIRED
                                                 "examples_installed;examples_configured" TIMEOUT 600)
  set(plugin ${ex}/libexample_racers.so)
  add_test(NAME examples.racers COMMAND ${prefix}/bin/vehsim racers --plugin ${plugin})
  set_tests_properties(examples.racers PROPERTIES PASS_REGULAR_EXPRESSION "pd-drone\tdrone\t.*stanley-car\tcar\t")
  add_test(NAME examples.step_loop COMMAND ${ex}/step_loop ${VEHSIM_TEST_WORLDS}/terrainC.json)
  set_tests_properties(examples.step_loop PROPERTIES PASS_REGULAR_EXPRESSION "\"finished\":true")
  set(tests examples.racers examples.step_loop)
  foreach(world A B C D E)
    foreach(racer pd-drone stanley-car)
      add_test(NAME examples.regression.terrain${world}.${racer}
               COMMAND ${prefix}/bin/vehsim race --racer ${racer} --plugin ${plugin} --only terrain${world}
                       --worlds ${VEHSIM_TEST_WORLDS} --check ${CMAKE_CURRENT_SOURCE_DIR}/regression/examples.json)
      list(APPEND tests examples.regression.terrain${world}.${racer})
    endforeach()
  endforeach()
  set_tests_properties(${tests} PROPERTIES FIXTURES_REQUIRED examples_built LABELS examples TIMEOUT 300)
endif()

# Fuzzing: a clang build of the readers instrumented for libFuzzer (tests/fuzz), then each fuzz
# target for VEHSIM_FUZZ_SECONDS from the shipped files, the shared corpus and the crash inputs
# found before (tests/fuzz/regressions, kept as regression tests). Any crash, leak, sanitizer
# report, hang or allocation over the limits of tests/fuzz/run_fuzzer.sh fails its test.
option(VEHSIM_TEST_FUZZ "Build the libFuzzer targets with clang and run each for a bounded time" ON)
set(VEHSIM_FUZZ_SECONDS 8 CACHE STRING "Seconds each fuzz target runs in the test suite")
find_program(VEHSIM_CLANGXX NAMES clang++ clang++-14)
if(VEHSIM_TEST_FUZZ AND NOT VEHSIM_CLANGXX)
  message(WARNING "vehsim: clang++ not found, the fuzz tests are left out (install it with .ci/install-deps)")
elseif(VEHSIM_TEST_FUZZ)
  set(fuzz ${CMAKE_BINARY_DIR}/fuzz)
  add_test(NAME fuzz.configure
           COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B ${fuzz} -DCMAKE_CXX_COMPILER=${VEHSIM_CLANGXX}
                   -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVEHSIM_FUZZ=ON -DVEHSIM_SANITIZE=address,undefined
                   -DVEHSIM_BUILD_TESTS=OFF -DVEHSIM_BUILD_BENCH=OFF -DVEHSIM_BUILD_PYTHON=OFF)
  add_test(NAME fuzz.build COMMAND ${CMAKE_COMMAND} --build ${fuzz} --target vehsim_fuzzers -j 2)
  set_tests_properties(fuzz.configure PROPERTIES FIXTURES_SETUP fuzz_configured LABELS fuzz)
  set_tests_properties(fuzz.build PROPERTIES FIXTURES_SETUP fuzz_built FIXTURES_REQUIRED fuzz_configured LABELS fuzz
                                             TIMEOUT 1200)
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds)
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions)
  set(fuzz_seeds_course_terrain ${PROJECT_SOURCE_DIR}/worlds/dd2438 ${PROJECT_SOURCE_DIR}/worlds/heightfield
                                ${VEHSIM_TEST_CORPUS}/dd2438)
  set(fuzz_seeds_heightfield_png ${seeds}/heightfield_png ${PROJECT_SOURCE_DIR}/worlds/heightfield)
  set(fuzz_seeds_heightfield_text ${seeds}/heightfield_text ${PROJECT_SOURCE_DIR}/worlds/heightfield)
  set(fuzz_seeds_movingai_map ${seeds}/movingai_map ${VEHSIM_TEST_CORPUS}/movingai)
  set(fuzz_seeds_movingai_scenarios ${seeds}/movingai_scenarios ${VEHSIM_TEST_CORPUS}/movingai)
  set(fuzz_seeds_trajectory_csv ${seeds}/trajectory_csv)
  set(fuzz_seeds_plan_json ${seeds}/plan_json)
  set(fuzz_seeds_baseline ${CMAKE_CURRENT_SOURCE_DIR}/regression)
  set(fuzz_seeds_ros_map_yaml ${seeds}/ros_map_yaml)
  set(fuzz_seeds_ros_map_pgm ${seeds}/ros_map_pgm)
  set(fuzz_seeds_ros_map_png ${seeds}/heightfield_png)
  set(fuzz_seeds_tum_track ${PROJECT_SOURCE_DIR}/worlds/circuits)
  foreach(name course_terrain heightfield_png heightfield_text movingai_map movingai_scenarios trajectory_csv plan_json
               baseline ros_map_yaml ros_map_pgm ros_map_png tum_track)
    add_test(NAME fuzz.${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzer.sh ${fuzz}/bin/fuzz_${name}
                     ${VEHSIM_FUZZ_SECONDS} ${fuzz}/work/${name} ${regressions}/${name} ${fuzz_seeds_${name}})
    set_tests_properties(fuzz.${name} PROPERTIES FIXTURES_REQUIRED fuzz_built LABELS fuzz TIMEOUT 300)
  endforeach()
endif()

# A sweep as a job array on a one-node Slurm cluster brought up for the test (root, slurm-wlm and
# munge); skipped, with the reason, where one cannot start.
add_test(NAME slurm.sweep_on_one_node COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/sweep_on_one_node.sh
                                              $<TARGET_FILE:vehsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.sweep_on_one_node PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE LABELS slurm)

# The docs against the code: the README's results table against the lap-time baseline, its two
# commands and links, and the layer table of docs/architecture.md against every folder's includes.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs.pytest COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                  ${CMAKE_CURRENT_SOURCE_DIR}/docs)
if(TARGET docs)
  # The headers' reference builds without a warning (Doxygen's WARN_AS_ERROR).
  add_test(NAME docs.doxygen COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target docs)
  set_tests_properties(docs.doxygen PROPERTIES LABELS docs TIMEOUT 300)
endif()
set_tests_properties(docs.pytest PROPERTIES ENVIRONMENT "VEHSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};VEHSIM_BIN=$<TARGET_FILE:vehsim>"
                                            LABELS docs TIMEOUT 120)
