# A project outside Trillium that uses only the installed package (tests/install/install_test.sh):
#   read_archive     Trillium::format only: reads and validates an object archive
#   render_archive   Trillium::runtime only: one CPU-evaluator frame of an object + light archive
# and, through the package's trillium_add_archive, bakes the scene it is given.
cmake_minimum_required(VERSION 3.25)
project(trillium_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(components format)
if(CONSUMER_RUNTIME)
  list(APPEND components runtime)
endif()
find_package(Trillium 0.1 CONFIG REQUIRED COMPONENTS ${components})

add_executable(read_archive read_archive.cpp)
target_link_libraries(read_archive PRIVATE Trillium::format)

if(CONSUMER_RUNTIME)
  add_executable(render_archive render_archive.cpp)
  target_link_libraries(render_archive PRIVATE Trillium::runtime)
endif()

if(CONSUMER_SCENE)
  trillium_add_archive(baked SCENE "${CONSUMER_SCENE}" OUTPUT baked.glb
    BAKE_ARGS --level 1 --dense 1 --atlas-res 32 --views 2 --rays-per-side 1 VALIDATE)
endif()
