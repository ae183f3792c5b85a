trillium_test(format_basis_tests
  SOURCES geodesic_tree_test.cpp haar_basis_test.cpp tree_mirror_test.cpp
  LINKS trillium::basis
  LABELS format)
