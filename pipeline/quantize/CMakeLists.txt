# Budgets (which coefficients each baked function keeps) ahead of the container's encodings.
trillium_library(trillium_pipeline_quantize
  SOURCES coefficient_budget.cpp
  PUBLIC trillium::basis
  PRIVATE fmt::fmt)
add_library(trillium::quantize ALIAS trillium_pipeline_quantize)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_quantize)
