# format/: the spherical basis that gives a coefficient its meaning, and the container (read,
# write, validate). No rendering; links nothing of pipeline/ or runtime/.
add_subdirectory(basis)
