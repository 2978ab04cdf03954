# Sweeps and the lap-time database: sweep specs expanded and sharded, raced into JSON Lines
# results, merged into SQLite, reported as charts and tables. Knows racers only through the
# registry, and nothing of the command line.
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
vehsim_library(sweeps src/sweep.cpp src/sweep_runner.cpp src/lap_db.cpp src/ompl_logs.cpp src/report.cpp)
target_link_libraries(vehsim_sweeps PUBLIC vehsim_sim vehsim_render PRIVATE nlohmann_json::nlohmann_json
                                    SQLite::SQLite3 Threads::Threads)
