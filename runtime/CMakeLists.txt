# runtime/: loads archives through format/ and shades them (CPU evaluator and OpenGL).
# Lean by design: no Embree, no OpenSubdiv.
trillium_add_subdirectories()
