# recoat: a binder-jet sand printer recoater model (see README.md and ../shared/design/).
cmake_minimum_required(VERSION 3.25)
project(recoat VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O3 for the contact kernels; no -ffast-math: determinism and NaN checks depend on IEEE semantics.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)  # threads over bodies and contact rows (libgomp, part of GCC)
find_package(MPI REQUIRED COMPONENTS CXX)  # `recoat sweep` under mpirun/srun (OpenMPI); only the recoat tool and its tests link it

add_subdirectory(firmware_model)
add_subdirectory(msgs)
add_subdirectory(sim)
add_subdirectory(bridge)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
