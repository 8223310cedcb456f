# Unit tests, one folder per stage of the product they test.
add_subdirectory(gl)
add_subdirectory(image)
add_subdirectory(metrics)
add_subdirectory(cli)
add_subdirectory(scene)
add_subdirectory(refrender)
add_subdirectory(pass)
add_subdirectory(select)
