# One folder of tests per module; each folder's CMakeLists.txt registers its GoogleTest binaries.
add_subdirectory(kinematics)
add_subdirectory(maps)
add_subdirectory(planner)
add_subdirectory(executor)
add_subdirectory(app)
