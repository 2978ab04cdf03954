find_package(SQLite3 REQUIRED)
add_executable(vehsim vehsim.cpp sweep_command.cpp db_command.cpp db_report.cpp lap_db.cpp)
target_link_libraries(vehsim PRIVATE vehsim_sim vehsim_race_snapshot CLI11::CLI11 nlohmann_json::nlohmann_json
                                     SQLite::SQLite3)
target_compile_definitions(vehsim PRIVATE VEHSIM_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/dd2438"
                                          VEHSIM_HEIGHTFIELD_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds/heightfield")
# The sweep results name the build: the project version and the commit configured from.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE VEHSIM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT VEHSIM_GIT_COMMIT)
  set(VEHSIM_GIT_COMMIT unknown)
endif()
target_compile_definitions(vehsim PRIVATE VEHSIM_VERSION="${PROJECT_VERSION}" VEHSIM_GIT_COMMIT="${VEHSIM_GIT_COMMIT}")
install(TARGETS vehsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
find_package(Threads REQUIRED)
target_link_libraries(vehsim PRIVATE Threads::Threads)
