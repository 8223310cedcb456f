# corpus/: see README.md
add_subdirectory(generator)
