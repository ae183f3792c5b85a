# `cmake --install` into a temporary prefix, then projects that know only that prefix: the
# layout, the headers' closure, find_package(Trillium) per component (a runtime-only consumer
# finds no Embree and no OpenSubdiv), the packaged trillium_add_archive, and pkg-config.
add_test(NAME install_and_consume
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh" "${CMAKE_BINARY_DIR}" "${TRILLIUM_SOURCE_ROOT}")
set_tests_properties(install_and_consume PROPERTIES LABELS install TIMEOUT 900)

# samples/embed/ built against the installed package, its image against trillium-player's for
# the same camera (relative MSE <= 1e-6), and README.md's embedding snippet checked against it.
add_test(NAME embed_consumer
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/embed_test.sh" "${CMAKE_BINARY_DIR}" "${TRILLIUM_SOURCE_ROOT}")
set_tests_properties(embed_consumer PROPERTIES LABELS install TIMEOUT 900)
