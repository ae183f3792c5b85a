# trillium_write_target_graph(FILE): every target of this configuration with the link items it
# names, written once the whole project is configured (called through cmake_language(DEFER)).
# One line per target, fields separated by '|':
#
#   name|layer|direct|interface
#
#   layer      the first folder of the target's source directory (format, runtime, pipeline,
#              samples, tests; "" for the top level), "imported" for an imported target
#   direct     LINK_LIBRARIES: what the target itself links (public and private)
#   interface  INTERFACE_LINK_LIBRARIES: what linking the target brings to its users
#
# Items are ';'-separated, aliases resolved to their targets and $<LINK_ONLY:>/$<BUILD_INTERFACE:>
# unwrapped; an item that is no target (a file, a -l flag) is kept as written. Imported targets
# that some item names are listed too, so the reader can follow them (embree, OpenSubdiv, TBB).

# The link items of property `property` of target `target`, normalised, into `out`.
function(trillium_graph_items out target property)
  get_target_property(raw ${target} ${property})
  set(items "")
  if(raw)
    foreach(item IN LISTS raw)
      # target_link_libraries() from another directory brackets items with ::@(dir) markers.
      if(item MATCHES "^::@")
        continue()
      endif()
      string(REGEX REPLACE "^\\$<(LINK_ONLY|BUILD_INTERFACE):(.*)>$" "\\2" item "${item}")
      if(item MATCHES "^\\$<INSTALL_INTERFACE:" OR item STREQUAL "")
        continue()
      endif()
      if(TARGET "${item}")
        get_target_property(aliased "${item}" ALIASED_TARGET)
        if(aliased)
          set(item "${aliased}")
        endif()
      endif()
      list(APPEND items "${item}")
    endforeach()
  endif()
  set(${out} "${items}" PARENT_SCOPE)
endfunction()

# Every buildsystem target of `dir` and its sub-directories, appended to `out`.
function(trillium_graph_targets out dir)
  get_property(found DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    trillium_graph_targets(below "${sub}")
    list(APPEND found ${below})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

function(trillium_write_target_graph file)
  trillium_graph_targets(todo "${CMAKE_SOURCE_DIR}")
  set(seen "")
  set(lines "")
  while(todo)
    list(POP_FRONT todo target)
    if(target IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${target}")
    get_target_property(imported ${target} IMPORTED)
    if(imported)
      set(layer imported)
      set(direct "")
    else()
      get_target_property(dir ${target} SOURCE_DIR)
      file(RELATIVE_PATH rel "${CMAKE_SOURCE_DIR}" "${dir}")
      string(REGEX REPLACE "/.*" "" layer "${rel}")
      trillium_graph_items(direct ${target} LINK_LIBRARIES)
    endif()
    trillium_graph_items(interface ${target} INTERFACE_LINK_LIBRARIES)
    foreach(item IN LISTS direct interface)
      if(TARGET "${item}")
        list(APPEND todo "${item}")
      endif()
    endforeach()
    string(APPEND lines "${target}|${layer}|${direct}|${interface}\n")
  endwhile()
  file(WRITE "${file}" "${lines}")
endfunction()
