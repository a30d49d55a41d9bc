# The mission dictionary (idl/dictionary): plan validation, commands and
# phases, the test bench's fault schema and schedule.
mcq_test(test_dictionary SOURCES test_validate.cpp test_command.cpp test_command_gate.cpp test_fault_yaml.cpp test_fault_schedule.cpp
  LIBS mcq_dictionary LABELS unit)
