# The layering the libraries keep (pipeline -> format <- runtime; runtime without Embree or
# OpenSubdiv), checked on this configuration's own target graph: once the whole project is
# configured, target_graph.cmake writes every target's link items to target_graph.txt, and
# check_layering.py follows them. check_layering_test.py feeds the checker small graphs that
# break each rule, so the check is known to fail when it should.
include("${CMAKE_CURRENT_SOURCE_DIR}/target_graph.cmake")
set(TRILLIUM_TARGET_GRAPH "${CMAKE_CURRENT_BINARY_DIR}/target_graph.txt")
# (A deferred call expands its arguments when it runs, at the top level: EVAL expands it now.)
cmake_language(EVAL CODE "cmake_language(DEFER DIRECTORY [[${CMAKE_SOURCE_DIR}]]
  CALL trillium_write_target_graph [[${TRILLIUM_TARGET_GRAPH}]])")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering_check
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py"
          "${TRILLIUM_TARGET_GRAPH}")
add_test(NAME layering_check_self_test
  COMMAND Python3::Interpreter -m unittest -v check_layering_test
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
# (No __pycache__ in the source tree.)
set_tests_properties(layering_check layering_check_self_test PROPERTIES
  LABELS build TIMEOUT 60 ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
