# The soak's smoke (ground/campaigns/soak.yaml is the whole soak: ./mcq soak).
add_test(NAME integration.soak_smoke
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_soak_smoke.sh ${PROJECT_BINARY_DIR}/bin
                 ${CMAKE_CURRENT_SOURCE_DIR}/soak-smoke.yaml)
set_tests_properties(integration.soak_smoke PROPERTIES LABELS integration TIMEOUT 900)
