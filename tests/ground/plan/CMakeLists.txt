mcq_test(test_ground_plan SOURCES test_plan_yaml.cpp test_scenario_yaml.cpp test_scenario_expect.cpp test_plan_mutations.cpp test_campaign_yaml.cpp
  test_plan_trajectory.cpp
  LIBS mcq_ground_plan LABELS unit)
