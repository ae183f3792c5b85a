# samples/embed: a program of its own that draws Trillium into its frame, built against an
# installed Trillium only:
#   cmake --install build --prefix /opt/trillium
#   cmake -S samples/embed -B embed-build -DCMAKE_PREFIX_PATH=/opt/trillium && cmake --build embed-build
# The program creates its GL context itself (EGL, surfaceless), so it links EGL; Trillium::runtime
# links neither EGL nor GLFW.
cmake_minimum_required(VERSION 3.25)
project(trillium_embed_sample CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Trillium 0.1 CONFIG REQUIRED COMPONENTS format runtime)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)

add_executable(trillium-embed embed.cpp)
target_compile_options(trillium-embed PRIVATE -Wall -Wextra -Werror)
target_link_libraries(trillium-embed PRIVATE Trillium::runtime OpenGL::OpenGL OpenGL::EGL)
