# cmake -DSRC=tests/node -DDIR=build/node -DNPM=npm [-DUSER="what goes without"] -P npm_ci.cmake
# Installs the pinned npm packages of SRC/package-lock.json into DIR with
# `npm ci` (the Node checks of tests/node, the report's three.js of
# ground/report/web). Offline-safe: nothing is fetched when DIR already holds
# this lock file's packages. A failed install (no registry, no npm) does not
# fail the build: DIR/install.stamp says why, and its users skip, naming it.
if(NOT USER)
  set(USER "the mission.mcap reader test will be skipped")
endif()
file(MAKE_DIRECTORY ${DIR})
file(READ ${SRC}/package-lock.json lock)
set(installed "")
if(EXISTS ${DIR}/package-lock.json AND EXISTS ${DIR}/node_modules/.package-lock.json)
  file(READ ${DIR}/package-lock.json installed)
endif()
if(installed STREQUAL lock)
  file(WRITE ${DIR}/install.stamp "ok\n")
  return()
endif()
if(NOT NPM)
  file(WRITE ${DIR}/install.stamp "failed: npm not found (apt-get install npm)\n")
  message(WARNING "npm not found: ${USER}")
  return()
endif()
configure_file(${SRC}/package.json ${DIR}/package.json COPYONLY)
configure_file(${SRC}/package-lock.json ${DIR}/package-lock.json COPYONLY)
execute_process(COMMAND ${NPM} ci --no-audit --no-fund --prefer-offline --loglevel=error
                WORKING_DIRECTORY ${DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 600)
if(rc EQUAL 0)
  file(WRITE ${DIR}/install.stamp "ok\n")
else()
  file(REMOVE ${DIR}/package-lock.json)  # tried again at the next build
  file(WRITE ${DIR}/install.stamp "failed: npm ci exited ${rc}: ${err}\n")
  message(WARNING "npm ci failed in ${DIR} (${rc}): ${USER}")
endif()
