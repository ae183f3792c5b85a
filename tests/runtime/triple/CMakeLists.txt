trillium_test(runtime_triple_tests
  SOURCES triple_product_test.cpp
  LINKS trillium::test_triple
  LABELS runtime)
