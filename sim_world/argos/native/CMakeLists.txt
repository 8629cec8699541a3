# The argos backend's compiled part: one shared library that is at the same
# time the Python extension (sim_world/argos/_native) and the ARGoS library
# holding the Krembot controller and the foraging loop functions.
# Built by tools/argos.sh against an ARGoS + Krembot install (ARGOS_PREFIX).
cmake_minimum_required(VERSION 3.16)
project(swarm_argos_world CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

if(NOT ARGOS_PREFIX)
  message(FATAL_ERROR "set -DARGOS_PREFIX=<the ARGoS + Krembot install prefix>")
endif()
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(_native MODULE
  bindings.cpp
  foraging_loop_functions.cpp
  krembot_forager.cpp
  physics_reset.cpp)
target_include_directories(_native PRIVATE
  ${ARGOS_PREFIX}/include
  ${ARGOS_PREFIX}/include/Krembot)
target_link_directories(_native PRIVATE ${ARGOS_PREFIX}/lib/argos3 ${ARGOS_PREFIX}/lib/Krembot)
target_link_libraries(_native PRIVATE
  argos3core_simulator
  argos3plugin_simulator_footbot
  argos3plugin_simulator_genericrobot
  argos3plugin_simulator_entities
  argos3plugin_simulator_dynamics2d
  Krembot)
target_compile_options(_native PRIVATE -Wall -Wno-unknown-pragmas)
# ARGoS registers controllers and loop functions in template statics of its
# factories: they must be the core library's, so no hidden visibility here
# (pybind11's default).
set_target_properties(_native PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF)
# Found at run time without LD_LIBRARY_PATH: an old-style RPATH (not RUNPATH),
# because ARGoS's own plugins carry none and need it for their dependencies.
target_link_options(_native PRIVATE -Wl,--disable-new-dtags)
set_target_properties(_native PROPERTIES
  BUILD_RPATH "${ARGOS_PREFIX}/lib/argos3;${ARGOS_PREFIX}/lib/Krembot"
  INSTALL_RPATH "${ARGOS_PREFIX}/lib/argos3;${ARGOS_PREFIX}/lib/Krembot")

install(TARGETS _native LIBRARY DESTINATION python)
