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
