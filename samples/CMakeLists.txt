# samples/: the player and the sample scenes.
