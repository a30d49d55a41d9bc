# mcq_campaign --slurm against a real single-node Slurm the test starts on
# localhost (root; exit 77, skipped, where it cannot start).
add_test(NAME integration.campaign_on_slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm_campaign.sh ${PROJECT_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR}/tests/scenarios/nominal-straight.yaml)
set_tests_properties(integration.campaign_on_slurm PROPERTIES LABELS integration TIMEOUT 900 SKIP_RETURN_CODE 77)
