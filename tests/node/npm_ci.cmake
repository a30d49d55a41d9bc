# cmake -DSRC=tests/node -DDIR=build/node -DNPM=npm -P npm_ci.cmake
# Installs the pinned npm packages of the MCAP check (package-lock.json) into
# DIR with `npm ci`. Offline-safe: nothing is fetched when DIR already holds
# this lock file's packages. A failed install (no registry, no npm) does not
# fail the build: DIR/install.stamp says why and the test skips, naming it.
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
  message(WARNING "npm not found: the mission.mcap reader test will be skipped")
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
  message(WARNING "npm ci failed in ${DIR} (${rc}): the mission.mcap reader test will be skipped")
endif()
