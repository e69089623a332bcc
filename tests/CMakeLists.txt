find_package(GTest REQUIRED)

if(KERF_BUILD_TESTS)
  add_subdirectory(unit)
  add_subdirectory(layering)
endif()
# Command-line tests, in Python: with an interpreter that has Debian's packages (pytest,
# matplotlib). /usr/bin/python3 by default: the python3 first on PATH may be another one.
if(KERF_BUILD_TESTS)
  find_program(KERF_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  add_test(NAME cli.kerf_sim
           COMMAND ${KERF_PYTHON3} -m pytest -q -p no:cacheprovider
                   --ignore=${CMAKE_CURRENT_SOURCE_DIR}/cli/test_study_trends.py ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  set_tests_properties(cli.kerf_sim PROPERTIES ENVIRONMENT "KERF_SIM=$<TARGET_FILE:kerf-sim>")
  # The study's trends in miniature: 15 runs, apart so that ctest runs it beside the rest.
  add_test(NAME cli.study_trends
           COMMAND ${KERF_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_study_trends.py)
  set_tests_properties(cli.study_trends PROPERTIES ENVIRONMENT "KERF_SIM=$<TARGET_FILE:kerf-sim>" TIMEOUT 1200)
  # The service end to end: a real kerf-server on loopback, driven by the real kerf CLI.
  add_test(NAME service.kerf_server
           COMMAND ${KERF_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/service)
  set_tests_properties(service.kerf_server PROPERTIES
    ENVIRONMENT "KERF_SERVER_BIN=$<TARGET_FILE:kerf-server>;KERF_CLI=$<TARGET_FILE:kerf>;KERF_SIM=$<TARGET_FILE:kerf-sim>;KERF_WORKER_BIN=$<TARGET_FILE:kerf-worker>;PYTHONPATH=${PROJECT_SOURCE_DIR}/clients/python;KERF_PROTO_PYTHON=${CMAKE_BINARY_DIR}/python"
    TIMEOUT 1200)
  # Tokens, roles and TLS against a real server, as an attacker would try them.
  add_test(NAME security.access
           COMMAND ${KERF_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/security)
  set_tests_properties(security.access PROPERTIES
    ENVIRONMENT "KERF_SERVER_BIN=$<TARGET_FILE:kerf-server>;KERF_CLI=$<TARGET_FILE:kerf>;KERF_SIM=$<TARGET_FILE:kerf-sim>;KERF_WORKER_BIN=$<TARGET_FILE:kerf-worker>;PYTHONPATH=${PROJECT_SOURCE_DIR}/clients/python;KERF_PROTO_PYTHON=${CMAKE_BINARY_DIR}/python"
    TIMEOUT 900)
  # cmake --install and the systemd unit (deploy/kerf-server.service), from this build.
  add_test(NAME deploy.install
           COMMAND ${KERF_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/deploy)
  set_tests_properties(deploy.install PROPERTIES ENVIRONMENT "KERF_BUILD_DIR=${CMAKE_BINARY_DIR}" TIMEOUT 600)
  # The web dashboard: its pure functions under Node, and the page in headless chromium
  # (deploy/install-deps.sh installs nodejs, chromium and chromium-driver).
  find_program(KERF_NODE NAMES node nodejs REQUIRED)
  add_test(NAME web.dashboard COMMAND ${KERF_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web/)
  add_test(NAME browser.dashboard
           COMMAND ${KERF_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/browser)
  set_tests_properties(browser.dashboard PROPERTIES
    ENVIRONMENT "KERF_SERVER_BIN=$<TARGET_FILE:kerf-server>;KERF_CLI=$<TARGET_FILE:kerf>;PYTHONPATH=${PROJECT_SOURCE_DIR}/clients/python;KERF_PROTO_PYTHON=${CMAKE_BINARY_DIR}/python"
    TIMEOUT 600)
endif()

if(KERF_BUILD_BENCH)
  add_subdirectory(bench)
endif()
