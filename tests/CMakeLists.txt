# One test binary for all unit and integration tests (one link step keeps the build fast).
include(GoogleTest)
file(GLOB_RECURSE NETDAE_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/reference/*_test.cc)
add_executable(netdae_tests ${NETDAE_TEST_SOURCES})
target_link_libraries(netdae_tests PRIVATE netdae_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(netdae_tests PRIVATE
  NETDAE_BINARY="$<TARGET_FILE:netdae>"
  NETDAE_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
add_dependencies(netdae_tests netdae)
gtest_discover_tests(netdae_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The ASV machine's experiments and their checks (models/asv/experiments.py, MODELS.md A5): six
# walking cycles instead of eight, two discarded as start-up, so that the suite stays fast.
add_test(NAME AsvExperiments.ChecksPass
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/models/asv/experiments.py --quick
          --netdae $<TARGET_FILE:netdae> --out ${CMAKE_CURRENT_BINARY_DIR}/asv)
set_tests_properties(AsvExperiments.ChecksPass PROPERTIES TIMEOUT 600)
