# libFuzzer targets, one per reader of user files, built by clang with -DVEHSIM_FUZZ=ON (and
# VEHSIM_SANITIZE=address,undefined). tests/fuzz/run_fuzzer.sh runs one for a bounded time; the
# test build runs them all as CTest tests labelled "fuzz".
set(VEHSIM_FUZZERS course_terrain heightfield_png heightfield_text movingai_map movingai_scenarios trajectory_csv plan_json
                   baseline ros_map_yaml ros_map_pgm ros_map_png tum_track)
add_custom_target(vehsim_fuzzers)
foreach(name ${VEHSIM_FUZZERS})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(vehsim_fuzzers fuzz_${name})
endforeach()
target_link_libraries(fuzz_course_terrain PRIVATE vehsim_worlds)
# Relative heightfield files resolve beside this (not necessarily existing) world file.
target_compile_definitions(fuzz_course_terrain PRIVATE
                           VEHSIM_FUZZ_WORLD_PATH="${PROJECT_SOURCE_DIR}/worlds/heightfield/fuzz.json")
target_link_libraries(fuzz_heightfield_png PRIVATE vehsim_worlds)
target_link_libraries(fuzz_heightfield_text PRIVATE vehsim_worlds)
target_link_libraries(fuzz_movingai_map PRIVATE vehsim_worlds)
target_link_libraries(fuzz_movingai_scenarios PRIVATE vehsim_worlds)
target_link_libraries(fuzz_trajectory_csv PRIVATE vehsim_render)
target_link_libraries(fuzz_plan_json PRIVATE vehsim_render)
target_link_libraries(fuzz_baseline PRIVATE vehsim_sim)
foreach(name ros_map_yaml ros_map_pgm ros_map_png tum_track)
  target_link_libraries(fuzz_${name} PRIVATE vehsim_worlds)
endforeach()
