# Warnings as errors on Trillium's own code only (third-party headers come in as SYSTEM).
add_library(trillium_warnings INTERFACE)
add_library(trillium::warnings ALIAS trillium_warnings)
# Exported with the libraries (static libraries name their private links), compile options and
# all; but only ever linked privately, so a consumer never compiles with them.
set_property(GLOBAL APPEND PROPERTY TRILLIUM_INSTALL_TARGETS trillium_warnings)
target_compile_options(trillium_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Werror -Wno-missing-field-initializers>)

# Sanitizers for the fuzz build.
add_library(trillium_sanitizers INTERFACE)
set_property(GLOBAL APPEND PROPERTY TRILLIUM_INSTALL_TARGETS trillium_sanitizers)
if(TRILLIUM_FUZZ)
  target_compile_options(trillium_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(trillium_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

# The include root of a Trillium library: the repository in the build tree, include/trillium
# once installed (cmake/TrilliumInstall.cmake), so "format/basis/geodesic_tree.h" works in both.
function(trillium_include_root name scope)
  target_include_directories(${name} ${scope} $<BUILD_INTERFACE:${TRILLIUM_SOURCE_ROOT}>
                                              $<INSTALL_INTERFACE:include/trillium>)
  set_property(GLOBAL APPEND PROPERTY TRILLIUM_INSTALL_TARGETS ${name})
  string(REGEX REPLACE "^trillium_" "" export_name "${name}")
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name})
endfunction()

# trillium_library(NAME <target> SOURCES ... LINKS ...): a static library rooted at the repository.
function(trillium_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  trillium_include_root(${name} PUBLIC)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE trillium::warnings trillium_sanitizers ${ARG_PRIVATE})
  if(TRILLIUM_FUZZ)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# trillium_executable(NAME <target> SOURCES ... LINKS ...)
function(trillium_executable name)
  cmake_parse_arguments(ARG "" "OUTPUT_NAME" "SOURCES;LINKS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE trillium::warnings trillium_sanitizers ${ARG_LINKS})
  if(ARG_OUTPUT_NAME)
    set_target_properties(${name} PROPERTIES OUTPUT_NAME ${ARG_OUTPUT_NAME})
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
endfunction()

# Adds every immediate sub-folder that has a CMakeLists.txt, in name order, so stages can be
# added without editing their parent.
function(trillium_add_subdirectories)
  file(GLOB children RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
  list(SORT children)
  foreach(child IN LISTS children)
    if(IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${child}" AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt")
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()
