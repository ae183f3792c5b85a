# trillium::metrics: image comparison (RMSE, relative MSE, PSNR, SSIM, worst pixel, means, the
# false-colour error picture), for `trillium compare` and the sweeps.
trillium_library(trillium_pipeline_metrics
  SOURCES
    error_picture.cpp
    metrics.cpp
    report_json.cpp
    ssim.cpp
  PUBLIC trillium::image nlohmann_json::nlohmann_json)
add_library(trillium::metrics ALIAS trillium_pipeline_metrics)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_metrics)
