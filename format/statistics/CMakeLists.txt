# Small statistics over measurements (header-only): the median the sweep and the player both
# report, written once where pipeline/ and the samples can both reach it.
add_library(trillium_format_statistics INTERFACE)
trillium_include_root(trillium_format_statistics INTERFACE)
add_library(trillium::statistics ALIAS trillium_format_statistics)
