# The MCAP reference reader (@mcap/core), Foxglove's OMG IDL decoder and its
# WebSocket client (@foxglove/ws-protocol with ws), pinned in
# package-lock.json, installed into build/node at build time; the integration
# tests read a whole mission's mission.mcap with them (docs/mcap.md) and
# watch a mission through its live view (docs/foxglove.md).
find_program(MCQ_NPM npm)
find_program(MCQ_NODE node)
set(MCQ_NODE_DIR ${PROJECT_BINARY_DIR}/node)
configure_file(check_mission_mcap.mjs ${MCQ_NODE_DIR}/check_mission_mcap.mjs COPYONLY)
configure_file(check_live_view.mjs ${MCQ_NODE_DIR}/check_live_view.mjs COPYONLY)
add_custom_command(OUTPUT ${MCQ_NODE_DIR}/install.stamp
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DDIR=${MCQ_NODE_DIR} -DNPM=${MCQ_NPM}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/npm_ci.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
          ${CMAKE_CURRENT_SOURCE_DIR}/npm_ci.cmake
  COMMENT "npm ci: @mcap/core, the OMG IDL decoder, Foxglove's WebSocket client" VERBATIM)
add_custom_target(mcq_node_packages ALL DEPENDS ${MCQ_NODE_DIR}/install.stamp)

# A short mission, then its mission.mcap read by @mcap/core (exit 77: skipped).
add_test(NAME integration.mission_mcap_reads_in_mcap_core
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_mission_mcap.sh ${PROJECT_BINARY_DIR}/bin
                 ${CMAKE_CURRENT_SOURCE_DIR}/../scenarios/nominal-straight.yaml ${MCQ_NODE_DIR})
set_tests_properties(integration.mission_mcap_reads_in_mcap_core PROPERTIES
                     LABELS integration TIMEOUT 600 SKIP_RETURN_CODE 77)

# A short mission with its live view, read by Foxglove's WebSocket client
# (@foxglove/ws-protocol; docs/foxglove.md) (exit 77: skipped).
add_test(NAME integration.live_view_reads_in_foxglove_client
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_live_view.sh ${PROJECT_BINARY_DIR}/bin
                 ${CMAKE_CURRENT_SOURCE_DIR}/../scenarios/nominal-straight.yaml ${MCQ_NODE_DIR})
set_tests_properties(integration.live_view_reads_in_foxglove_client PROPERTIES
                     LABELS integration TIMEOUT 600 SKIP_RETURN_CODE 77)
