# samples/: the player and the sample scenes. samples/embed/ is a project of its own, built
# against an installed Trillium (tests/install/embed_test.sh), not part of this build.
add_subdirectory(player)
