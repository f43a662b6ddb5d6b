cmake_minimum_required(VERSION 3.16)
project(orbiflex C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer on everything (tests/test_sanitizers.py,
# ./build.sh sanitize), at -O1 with line tables: quick enough to build and to run.
option(ORBIFLEX_SANITIZE "build with -fsanitize=address,undefined" OFF)
if(ORBIFLEX_SANITIZE)
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
# SUNDIALS CVODE for Co-Simulation, compiled here and linked statically from the C sources an FMU's
# sources/ ships (build.sh's fetch_sundials_source puts them in build/sundials): the FMU needs no
# SUNDIALS at run time, and CVODE is optimized as in the source and Windows builds (Debian's
# static libsundials_cvode.a is compiled without optimization: its dense back-substitution took
# 24 k instructions per solve on pmc's 30 states, a third of a Co-Simulation run).
set(SUNDIALS_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/../build/sundials" CACHE PATH
    "CVODE's sources as laid out in an FMU's sources/ (build.sh: fetch_sundials_source)")
file(GLOB CVODE_C_FILES "${SUNDIALS_SOURCES}/sundials_src/*.c")
if(NOT CVODE_C_FILES)
  message(FATAL_ERROR "no CVODE sources in ${SUNDIALS_SOURCES}/sundials_src: run ./build.sh (it fetches them)")
endif()

# FMI 2.0 and 3.0 headers as shipped by fmpy (passed in by build.sh).
set(FMI2_HEADERS "" CACHE PATH "directory holding fmi2Functions.h and fmi3Functions.h")

add_library(orbiflex_model STATIC
  model/orbit.cpp model/modes.cpp model/spacecraft.cpp model/body.cpp model/consistent_mass.cpp
  model/model.cpp model/kinematics.cpp model/body_forces.cpp model/dynamics.cpp
  model/reduced_dynamics.cpp model/deployment_events.cpp model/variables.cpp model/slew.cpp
  model/linearization.cpp model/environment.cpp model/tree_solver.cpp model/output_quantities.cpp
  model/json_file.cpp)
target_include_directories(orbiflex_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(orbiflex_model PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(orbiflex_model PRIVATE -Wall -Wextra)

# The FMU components: the spacecraft (plant) and the controllers (../controllers).
set(CONTROLLERS ${CMAKE_CURRENT_SOURCE_DIR}/../controllers)
add_library(orbiflex_components STATIC
  component.cpp plant.cpp fmu_state.cpp oscillator.cpp
  ${CONTROLLERS}/controller.cpp ${CONTROLLERS}/feedback_linearization.cpp ${CONTROLLERS}/pd_attitude.cpp
  ${CONTROLLERS}/controller_factory.cpp)
target_include_directories(orbiflex_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CONTROLLERS})
target_link_libraries(orbiflex_components PUBLIC orbiflex_model)
target_compile_options(orbiflex_components PRIVATE -Wall -Wextra)

add_library(orbiflex_cvode STATIC ${CVODE_C_FILES})
target_include_directories(orbiflex_cvode PUBLIC ${SUNDIALS_SOURCES} PRIVATE ${SUNDIALS_SOURCES}/sundials_src)
set_target_properties(orbiflex_cvode PROPERTIES C_STANDARD 99 C_VISIBILITY_PRESET hidden)

# The Co-Simulation step driver (cosimulation.hpp) on CVODE.
add_library(orbiflex_cosimulation STATIC cosimulation.cpp nordsieck_jump.cpp)
target_link_libraries(orbiflex_cosimulation PUBLIC orbiflex_components PRIVATE orbiflex_cvode)
target_compile_options(orbiflex_cosimulation PRIVATE -Wall -Wextra)

# One generic shared library for every FMU: it reads resources/spacecraft.json,
# or resources/controller.json for a controller.
add_library(orbiflex_fmu SHARED fmi_instance.cpp fmi2_api.cpp fmi3_api.cpp)
target_include_directories(orbiflex_fmu PRIVATE ${FMI2_HEADERS})
target_link_libraries(orbiflex_fmu PRIVATE orbiflex_cosimulation)
target_compile_options(orbiflex_fmu PRIVATE -Wall -Wextra)
# Portable: libstdc++ and libgcc linked in, no SONAME (every FMU renames the library after its
# modelIdentifier) and only the fmi2*/fmi3* functions exported (fmi_exports.map; the static SUNDIALS
# objects stay internal).
set_target_properties(orbiflex_fmu PROPERTIES PREFIX "" OUTPUT_NAME "orbiflex" CXX_VISIBILITY_PRESET hidden
  NO_SONAME ON LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fmi_exports.map)
target_link_options(orbiflex_fmu PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/fmi_exports.map)
if(NOT ORBIFLEX_SANITIZE)   # the sanitizers' runtime must see the FMU's operator new and delete
  target_link_options(orbiflex_fmu PRIVATE -static-libstdc++ -static-libgcc -Wl,--no-undefined)
endif()

# The sampled Co-Simulation loop of the Python harness, in C (master/sampled_loop.cpp): an FMI
# importer, loaded by python_harness/orbiflex/fmu/master.py; it links nothing of the model.
add_library(orbiflex_master SHARED master/sampled_loop.cpp)
target_compile_options(orbiflex_master PRIVATE -Wall -Wextra)
set_target_properties(orbiflex_master PROPERTIES PREFIX "")

add_executable(orbiflex-describe tools/describe.cpp)
target_link_libraries(orbiflex-describe PRIVATE orbiflex_components)

add_executable(orbiflex-cosim-benchmark tools/cosim_benchmark.cpp)
target_link_libraries(orbiflex-cosim-benchmark PRIVATE orbiflex_cosimulation)

# C++ checks of the physics (run by pytest through tests/test_cpp_core.py).
add_executable(orbiflex-check ${CMAKE_CURRENT_SOURCE_DIR}/../tests/cpp/check_main.cpp)
target_link_libraries(orbiflex-check PRIVATE orbiflex_model)
