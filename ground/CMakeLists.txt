add_subdirectory(plan)
add_subdirectory(report)
add_subdirectory(app)
