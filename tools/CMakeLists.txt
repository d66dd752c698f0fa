# The `recoat` command line: one binary, a file per subcommand under tools/recoat/.
file(GLOB recoat_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/recoat/*.cpp)
# The counting operator new (tools/allocation_counter/): in `recoat` for its benchmark and in the
# firmware tests, one copy of the code.
add_library(recoat_allocation_counter OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/allocation_counter/allocation_counter.cpp)
target_include_directories(recoat_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
add_executable(recoat ${recoat_cli_sources} $<TARGET_OBJECTS:recoat_allocation_counter>)
target_link_libraries(recoat PRIVATE recoat_sim nlohmann_json::nlohmann_json CLI11::CLI11
                      MPI::MPI_CXX)  # sweep_mpi.cpp: `recoat sweep` under mpirun; sim stays free of MPI
# The shipped calibration (tools/recoat/data/calibration.json) is read from the source tree.
target_compile_definitions(recoat PRIVATE RECOAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The effects benchmark's two programs (`recoat bench --effects` runs both, found beside
# `recoat`): the reference spreading case linked against the engine as built
# (recoat-effects-case) and against the engine built without cohesion and drag
# (recoat-effects-baseline, sim/CMakeLists.txt). The same main, so both time the same work.
foreach(variant case baseline)
  set(sim_library recoat_sim)
  if(variant STREQUAL "baseline")
    set(sim_library recoat_sim_baseline)
  endif()
  add_executable(recoat-effects-${variant} ${CMAKE_CURRENT_SOURCE_DIR}/effects_bench/main.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/recoat/effects_bench_case.cpp)
  target_link_libraries(recoat-effects-${variant} PRIVATE ${sim_library} nlohmann_json::nlohmann_json)
endforeach()
