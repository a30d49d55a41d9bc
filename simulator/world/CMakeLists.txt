# mcq_world: lava-tube worlds (YAML + analytic free space, generated mesh),
# mesh loading, Embree queries and the OctoMap ground-truth export.
mcq_library(mcq_world
  SOURCES
    world_spec.cpp
    roughness.cpp
    cave_model.cpp
    piece_clip.cpp
    world_mesh.cpp
    mesh_io.cpp
    embree_scene.cpp
    world.cpp
    truth_export.cpp
    leak_finder.cpp
    map_check.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS embree yaml-cpp assimp::assimp mcq::octomap)

# mcq_world_tool: build a world's mesh (OBJ) and truth (.bt) from the command line.
add_executable(mcq_world_tool world_tool.cpp)
target_link_libraries(mcq_world_tool PRIVATE mcq_world mcq_tool)
target_compile_options(mcq_world_tool PRIVATE ${MCQ_WARNINGS})
