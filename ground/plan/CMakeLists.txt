# ground/plan: the mission plan and scenario file formats (YAML), with
# errors that name the field and the line. See docs/ground.md.
mcq_library(mcq_ground_plan
  SOURCES
    yaml_fields.cpp
    plan_yaml.cpp
    trajectory_yaml.cpp
    scenario_yaml.cpp
    path_resolve.cpp
    campaign_yaml.cpp
  PUBLIC_LIBS mcq_dictionary
  # The scenario's fault list and vehicle file are checked with the dictionary's
  # parsers, the simulator's own.
  PRIVATE_LIBS yaml-cpp)
# Fallback root for repo-relative paths in scenario files.
target_compile_definitions(mcq_ground_plan PRIVATE MCQ_GROUND_REPO_ROOT="${PROJECT_SOURCE_DIR}")
