# trillium_add_archive: bake a scene (and optionally its light) as a build step that knows its
# inputs.
#
#   trillium_add_archive(<name>
#     SCENE <scene.json>  OUTPUT <object.glb>
#     [PRESET paper|all-frequency]       # default: the bake's own choice from the environment
#     [LIGHT <env.exr|scene.json> LIGHT_OUTPUT <light.glb>]
#     [BAKE_ARGS <flag>...] [LIGHT_ARGS <flag>...]
#     [SHARDS <n>]                       # fan the bake out into n steps, then `trillium merge`
#     [VALIDATE])                        # also run trillium-validate on the result(s)
#
# SHARDS n makes n independent build steps `trillium bake --shard i/n` (each with its own
# depfile) and one `trillium merge` step, so `ninja -j`, or any distributed Ninja/CMake executor,
# spreads the bake; the merged archive is the unsharded bake's bytes.
#
# Adds a target <name> (part of ALL) that builds the outputs. `trillium bake` and `trillium light`
# write a depfile (--depfile) naming every file they read: the scene, its meshes, glTF buffers
# and images, textures, and the environment when it chose the preset. So editing any of them
# rebuilds the archive, and nothing else does; a build with no change does no work. The outputs
# are the same bytes for any thread count and any checkout directory.
#
# The tools: TRILLIUM_EXECUTABLE and TRILLIUM_VALIDATE_EXECUTABLE if set, else the targets
# Trillium::trillium / Trillium::trillium-validate (an installed package), else trillium_cli /
# trillium_validate (this source tree).
include_guard(GLOBAL)

function(_trillium_tool out_var variable installed_target tree_target)
  if(DEFINED ${variable})
    set(${out_var} "${${variable}}" PARENT_SCOPE)
  elseif(TARGET ${installed_target})
    set(${out_var} "$<TARGET_FILE:${installed_target}>" PARENT_SCOPE)
  elseif(TARGET ${tree_target})
    set(${out_var} "$<TARGET_FILE:${tree_target}>" PARENT_SCOPE)
  else()
    message(FATAL_ERROR "trillium_add_archive: set ${variable} or find_package(Trillium)")
  endif()
endfunction()

function(trillium_add_archive name)
  cmake_parse_arguments(ARG "VALIDATE" "SCENE;OUTPUT;PRESET;LIGHT;LIGHT_OUTPUT;SHARDS"
                        "BAKE_ARGS;LIGHT_ARGS" ${ARGN})
  if(NOT ARG_SCENE OR NOT ARG_OUTPUT)
    message(FATAL_ERROR "trillium_add_archive(${name}): SCENE and OUTPUT are required")
  endif()
  if(ARG_LIGHT AND NOT ARG_LIGHT_OUTPUT)
    message(FATAL_ERROR "trillium_add_archive(${name}): LIGHT needs LIGHT_OUTPUT")
  endif()
  _trillium_tool(trillium TRILLIUM_EXECUTABLE Trillium::trillium trillium_cli)
  cmake_path(ABSOLUTE_PATH ARG_SCENE BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
  cmake_path(ABSOLUTE_PATH ARG_OUTPUT BASE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set(outputs "${ARG_OUTPUT}")

  set(preset_args "")
  if(ARG_PRESET)
    set(preset_args --preset "${ARG_PRESET}")
  endif()
  if(NOT ARG_SHARDS OR ARG_SHARDS LESS_EQUAL 1)
    add_custom_command(
      OUTPUT "${ARG_OUTPUT}"
      COMMAND "${trillium}" bake "${ARG_SCENE}" -o "${ARG_OUTPUT}" ${preset_args} ${ARG_BAKE_ARGS}
              --depfile "${ARG_OUTPUT}.d" -q
      DEPENDS "${ARG_SCENE}"
      DEPFILE "${ARG_OUTPUT}.d"
      COMMENT "trillium bake ${ARG_SCENE}"
      VERBATIM)
  else()
    set(shards "")
    math(EXPR last "${ARG_SHARDS} - 1")
    foreach(i RANGE 0 ${last})
      set(shard "${ARG_OUTPUT}.shard-${i}-of-${ARG_SHARDS}.glb")
      add_custom_command(
        OUTPUT "${shard}"
        COMMAND "${trillium}" bake "${ARG_SCENE}" -o "${shard}" ${preset_args} ${ARG_BAKE_ARGS}
                --shard "${i}/${ARG_SHARDS}" --depfile "${shard}.d" -q
        DEPENDS "${ARG_SCENE}"
        DEPFILE "${shard}.d"
        COMMENT "trillium bake ${ARG_SCENE} (shard ${i}/${ARG_SHARDS})"
        VERBATIM)
      list(APPEND shards "${shard}")
    endforeach()
    add_custom_command(
      OUTPUT "${ARG_OUTPUT}"
      COMMAND "${trillium}" merge ${shards} -o "${ARG_OUTPUT}"
      DEPENDS ${shards}
      COMMENT "trillium merge ${ARG_SHARDS} shards -> ${ARG_OUTPUT}"
      VERBATIM)
  endif()

  if(ARG_LIGHT)
    cmake_path(ABSOLUTE_PATH ARG_LIGHT BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
    cmake_path(ABSOLUTE_PATH ARG_LIGHT_OUTPUT BASE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    add_custom_command(
      OUTPUT "${ARG_LIGHT_OUTPUT}"
      COMMAND "${trillium}" light "${ARG_LIGHT}" -o "${ARG_LIGHT_OUTPUT}" ${ARG_LIGHT_ARGS}
              --depfile "${ARG_LIGHT_OUTPUT}.d" -q
      DEPENDS "${ARG_LIGHT}"
      DEPFILE "${ARG_LIGHT_OUTPUT}.d"
      COMMENT "trillium light ${ARG_LIGHT}"
      VERBATIM)
    list(APPEND outputs "${ARG_LIGHT_OUTPUT}")
  endif()

  if(ARG_VALIDATE)
    _trillium_tool(validate TRILLIUM_VALIDATE_EXECUTABLE Trillium::trillium-validate
                   trillium_validate)
    set(stamp "${CMAKE_CURRENT_BINARY_DIR}/${name}.validated")
    add_custom_command(
      OUTPUT "${stamp}"
      COMMAND "${validate}" ${outputs}
      COMMAND "${CMAKE_COMMAND}" -E touch "${stamp}"
      DEPENDS ${outputs}
      COMMENT "trillium-validate ${name}"
      VERBATIM)
    list(APPEND outputs "${stamp}")
  endif()
  add_custom_target(${name} ALL DEPENDS ${outputs})
endfunction()
