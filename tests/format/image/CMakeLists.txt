trillium_test(format_image_tests
  SOURCES image_io_test.cpp tonemap_test.cpp
  LINKS trillium::image trillium::io OpenEXR::OpenEXR ZLIB::ZLIB
  LABELS format)
