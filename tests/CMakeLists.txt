find_package(GTest REQUIRED)
include(GoogleTest)

set(VEHSIM_TEST_WORLDS "${PROJECT_SOURCE_DIR}/worlds/dd2438")
set(VEHSIM_TEST_CORPUS "${PROJECT_SOURCE_DIR}/../shared/corpus")

function(vehsim_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE vehsim_sim GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VEHSIM_TEST_WORLDS="${VEHSIM_TEST_WORLDS}"
                                             VEHSIM_TEST_CORPUS="${VEHSIM_TEST_CORPUS}"
                                             VEHSIM_BIN="$<TARGET_FILE:vehsim>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

vehsim_test(test_worlds test_worlds.cpp)
vehsim_test(test_clearance test_clearance.cpp)
vehsim_test(test_planners test_planners.cpp)
vehsim_test(test_controllers test_controllers.cpp)
vehsim_test(test_drone_race test_drone_race.cpp)
vehsim_test(test_cli test_cli.cpp)
add_dependencies(test_cli vehsim)

# OMPL is only a test oracle (Debian libompl-dev, installed by .ci/install-deps).
find_package(ompl QUIET)
if(ompl_FOUND OR OMPL_FOUND)
  vehsim_test(test_reeds_shepp test_reeds_shepp.cpp)
  target_include_directories(test_reeds_shepp SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(test_reeds_shepp PRIVATE ${OMPL_LIBRARIES})
  target_compile_definitions(test_reeds_shepp PRIVATE VEHSIM_HAVE_OMPL=1)
else()
  message(WARNING "OMPL not found: Reeds-Shepp lengths are tested without the OMPL oracle")
  vehsim_test(test_reeds_shepp test_reeds_shepp.cpp)
endif()
vehsim_test(test_hybrid_a_star test_hybrid_a_star.cpp)
vehsim_test(test_car test_car.cpp)
vehsim_test(test_render test_render.cpp)
target_link_libraries(test_render PRIVATE vehsim_race_snapshot)

# Lap-time regression suite: one CTest test per world and vehicle, against the checked-in
# baseline. Refresh it on purpose with `vehsim race --write-baseline tests/regression/laptimes.json`.
set(VEHSIM_BASELINE "${CMAKE_CURRENT_SOURCE_DIR}/regression/laptimes.json")
foreach(world A B C D E)
  foreach(vehicle drone car)
    add_test(NAME regression.terrain${world}.${vehicle}
             COMMAND vehsim race --vehicle ${vehicle} --only terrain${world} --check ${VEHSIM_BASELINE})
    set_tests_properties(regression.terrain${world}.${vehicle} PROPERTIES LABELS regression TIMEOUT 300)
  endforeach()
endforeach()
