# The scans of libcgal-demo (bunny00, armadillo, ChineseDragon-10kv) are extracted into the build
# tree; the scan tests fail (they do not skip) when the package is missing: ./run setup installs it.
find_file(TRILLIUM_CGAL_DATA data.tar.gz PATHS /usr/share/doc/libcgal-dev NO_DEFAULT_PATH)
set(cgal_dir "${CMAKE_CURRENT_BINARY_DIR}/cgal")
set(cgal_meshes bunny00.off armadillo.off ChineseDragon-10kv.off)
set(cgal_outputs "")
foreach(m IN LISTS cgal_meshes)
  list(APPEND cgal_outputs "${cgal_dir}/data/meshes/${m}")
endforeach()
if(TRILLIUM_CGAL_DATA)
  list(TRANSFORM cgal_meshes PREPEND "data/meshes/" OUTPUT_VARIABLE cgal_members)
  add_custom_command(OUTPUT ${cgal_outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory "${cgal_dir}"
    COMMAND tar xzf "${TRILLIUM_CGAL_DATA}" -C "${cgal_dir}" ${cgal_members}
    COMMAND ${CMAKE_COMMAND} -E touch ${cgal_outputs}
    DEPENDS "${TRILLIUM_CGAL_DATA}"
    COMMENT "Extracting the libcgal-demo scans")
endif()
add_custom_target(trillium_cgal_meshes DEPENDS ${cgal_outputs})

trillium_test(pipeline_parameterize_tests
  SOURCES atlas_test.cpp ground_atlas_test.cpp packer_test.cpp
  LINKS trillium::pipeline_parameterize trillium::pipeline_subdivide
  LABELS pipeline)

trillium_test(pipeline_parameterize_scan_tests
  SOURCES atlas_scan_test.cpp
  LINKS trillium::pipeline_parameterize trillium::pipeline_subdivide trillium::import
  LABELS pipeline)
target_compile_definitions(pipeline_parameterize_scan_tests PRIVATE
  TRILLIUM_CGAL_MESHES="${cgal_dir}/data/meshes")
if(TRILLIUM_CGAL_DATA)
  add_dependencies(pipeline_parameterize_scan_tests trillium_cgal_meshes)
endif()

# The atlas report: the measurements of the closing note (not a test; see its header).
trillium_executable(atlas_report
  SOURCES atlas_report.cpp
  LINKS trillium::pipeline_parameterize trillium::pipeline_subdivide trillium::import CLI11::CLI11
        fmt::fmt
        nlohmann_json::nlohmann_json PkgConfig::STB)
target_include_directories(atlas_report PRIVATE "${TRILLIUM_SOURCE_ROOT}")
