# format/conventions is header-only; trillium::scene brings the include root and glm.
trillium_test(format_conventions_tests
  SOURCES conventions_test.cpp
  LINKS trillium::scene
  LABELS format)
