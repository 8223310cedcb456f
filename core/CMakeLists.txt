# core/: the product. Depends on third-party libraries only, never on refrender, conformance, perf or reports.
add_subdirectory(support)
add_subdirectory(gl)
add_subdirectory(lang)
