# format/: the spherical basis that gives a coefficient its meaning, the conventions a scene is
# read with, and the container (read, write, validate). No rendering; links nothing of pipeline/
# or runtime/. One sub-folder per part.
trillium_add_subdirectories()
