# samples/: the player and the sample scenes.
trillium_add_subdirectories()
