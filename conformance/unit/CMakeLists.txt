# Unit tests, one folder per stage of the product they test.
add_subdirectory(gl)
add_subdirectory(image)
add_subdirectory(metrics)
add_subdirectory(cli)
