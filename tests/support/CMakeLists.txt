# Helpers the tests and the benchmarks share (header-only). Built whenever tests/ is, so the
# benchmarks have them without the tests.

# The CPU triple products (triple_product.h): the reference the evaluator and the GLSL products
# are checked and timed against. Not installed: no runtime code uses them.
add_library(trillium_test_triple INTERFACE)
target_include_directories(trillium_test_triple INTERFACE "${TRILLIUM_SOURCE_ROOT}")
target_link_libraries(trillium_test_triple INTERFACE trillium::basis)
add_library(trillium::test_triple ALIAS trillium_test_triple)
