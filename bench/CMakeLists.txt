# The benchmark programs are built by the target `bench` (the release build preset builds it with
# everything else; the test build leaves them out, so that a fresh clone's test command is quick).
add_custom_target(bench)
add_executable(vehsim_bench EXCLUDE_FROM_ALL bench_races.cpp)
target_link_libraries(vehsim_bench PRIVATE vehsim_racers vehsim_render benchmark::benchmark)
target_compile_definitions(vehsim_bench PRIVATE VEHSIM_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/dd2438"
                                               VEHSIM_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpus")


# Rivals from OMPL (Debian libompl-dev), where it is installed.
find_package(ompl QUIET)
if(ompl_FOUND OR OMPL_FOUND)
  add_executable(vehsim_bench_ompl EXCLUDE_FROM_ALL bench_ompl.cpp)
  target_include_directories(vehsim_bench_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(vehsim_bench_ompl PRIVATE vehsim_racers ${OMPL_LIBRARIES})
  target_compile_definitions(vehsim_bench_ompl PRIVATE VEHSIM_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/dd2438")

  # The car's own reference: its limits measured in Bullet (straight runs, skidpads), a
  # quasi-steady-state lap of them along the racing line the car racer chose, and one along the
  # minimum-time path of its route, headed from the start on OMPL's Dubins curves.
  add_executable(vehsim_car_reference EXCLUDE_FROM_ALL car_reference.cpp car_limits.cpp)
  target_include_directories(vehsim_car_reference SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(vehsim_car_reference PRIVATE vehsim_racers vehsim_render ${OMPL_LIBRARIES})
  target_compile_definitions(vehsim_car_reference PRIVATE VEHSIM_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/dd2438")
endif()

# Reference laps on circuits: QSS flying laps of given lines and the centre line, under the car's
# limits measured in Bullet (car_limits.cpp).
add_executable(vehsim_track_reference EXCLUDE_FROM_ALL track_reference.cpp car_limits.cpp)
target_link_libraries(vehsim_track_reference PRIVATE vehsim_racers)

# Drone path quality over the MovingAI corpus against a reference shortest path.
add_executable(vehsim_corpus_paths EXCLUDE_FROM_ALL corpus_paths.cpp reference_path.cpp)
target_link_libraries(vehsim_corpus_paths PRIVATE vehsim_racers)
target_compile_definitions(vehsim_corpus_paths PRIVATE VEHSIM_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpus")

# The car's distance-only lower bound on the course terrains, from a straight full-throttle run.
add_executable(vehsim_car_bound EXCLUDE_FROM_ALL car_bound.cpp)
target_link_libraries(vehsim_car_bound PRIVATE vehsim_racers)
target_compile_definitions(vehsim_car_bound PRIVATE VEHSIM_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/dd2438")


foreach(t vehsim_bench vehsim_bench_ompl vehsim_car_reference vehsim_corpus_paths vehsim_car_bound vehsim_track_reference)
  if(TARGET ${t})
    add_dependencies(bench ${t})
  endif()
endforeach()
