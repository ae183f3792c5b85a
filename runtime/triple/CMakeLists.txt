# Triple product evaluators (header-only templates over the basis tables).
add_library(trillium_runtime_triple INTERFACE)
trillium_include_root(trillium_runtime_triple INTERFACE)
target_link_libraries(trillium_runtime_triple INTERFACE trillium::basis)
add_library(trillium::triple ALIAS trillium_runtime_triple)
