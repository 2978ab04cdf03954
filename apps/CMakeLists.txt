add_executable(vehsim vehsim.cpp cli_common.cpp race_command.cpp sweep_command.cpp db_command.cpp replay_command.cpp)
target_link_libraries(vehsim PRIVATE vehsim_racers vehsim_sweeps vehsim_render CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(vehsim PRIVATE VEHSIM_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/dd2438"
                                          VEHSIM_HEIGHTFIELD_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/heightfield"
                                          VEHSIM_CIRCUIT_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/circuits")
# The sweep results name the build: the project version and the commit it was built from (the
# header is regenerated at every build, rewritten only when HEAD moved).
set(VEHSIM_GIT_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/vehsim_git_commit.hpp)
add_custom_target(
  vehsim_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${VEHSIM_GIT_COMMIT_HEADER} -P
          ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${VEHSIM_GIT_COMMIT_HEADER}
  COMMENT "Naming the build's git commit")
add_dependencies(vehsim vehsim_git_commit)
target_include_directories(vehsim PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(vehsim PRIVATE VEHSIM_VERSION="${PROJECT_VERSION}")
install(TARGETS vehsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
find_package(Threads REQUIRED)
target_link_libraries(vehsim PRIVATE Threads::Threads)
