# trillium-validate: the format validation tool. Links format/ only.
trillium_library(trillium_format_validate
  SOURCES validator.cpp
  PUBLIC trillium::container trillium::basis nlohmann_json::nlohmann_json)
add_library(trillium::validate ALIAS trillium_format_validate)

trillium_executable(trillium_validate OUTPUT_NAME trillium-validate
  SOURCES main.cpp
  LINKS trillium::validate CLI11::CLI11)
