trillium_test(format_scene_tests
  SOURCES scene_test.cpp gltf_scene_test.cpp
  LINKS trillium::scene
  LABELS format)
