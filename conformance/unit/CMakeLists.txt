# Unit tests, one folder per stage of the product they test.
add_subdirectory(gl)
add_subdirectory(lang)
add_subdirectory(cli)
