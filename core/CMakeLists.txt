# core/: the product. Depends on third-party libraries only, never on refrender, conformance, perf or reports.
add_subdirectory(support)
add_subdirectory(scene)
add_subdirectory(pass)
add_subdirectory(ir)
add_subdirectory(select)
add_subdirectory(gl)
add_subdirectory(lang)
add_subdirectory(image)
