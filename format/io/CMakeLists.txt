# trillium::io: atomic file output (format/io/atomic_file.h), shared by the container's archive
# writer, the image writers and the pipeline's text and mesh writers. Needs nothing but POSIX.
trillium_library(trillium_format_io SOURCES atomic_file.cpp)
add_library(trillium::io ALIAS trillium_format_io)
