include(GoogleTest)

# A test that talks DDS: it runs in a private network namespace with loopback only
# (tests/isolated.sh), so nothing leaves the machine and parallel tests cannot discover each
# other. Each also gets a domain id of its own, in case namespaces are not available.
#   evoloop_add_dds_test(NAME n COMMAND cmd args... [TIMEOUT s])
set_property(GLOBAL PROPERTY EVOLOOP_NEXT_TEST_DOMAIN 10)
function(evoloop_add_dds_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "COMMAND" ${ARGN})
  get_property(domain GLOBAL PROPERTY EVOLOOP_NEXT_TEST_DOMAIN)
  math(EXPR next "${domain} + 1")
  set_property(GLOBAL PROPERTY EVOLOOP_NEXT_TEST_DOMAIN ${next})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME ${ARG_NAME} COMMAND ${PROJECT_SOURCE_DIR}/tests/isolated.sh ${ARG_COMMAND})
  set_tests_properties(${ARG_NAME} PROPERTIES TIMEOUT ${ARG_TIMEOUT}
                       ENVIRONMENT "ROS_DOMAIN_ID=${domain};EVOLOOP_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
endfunction()

# A GoogleTest executable with no network use; each test case becomes a ctest entry.
#   evoloop_add_gtest(target sources... LIBS libs...)
function(evoloop_add_gtest target)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${target} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest_main evoloop_warnings)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE EVOLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 30)
endfunction()

# A multi-process test: a GoogleTest executable that starts evoloop's programs (from
# $EVOLOOP_BIN) and talks DDS to them, run whole in a private network namespace.
#   evoloop_add_process_test(NAME name SOURCES a.cc ... LIBS libs... [TIMEOUT s])
function(evoloop_add_process_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  set(target ${ARG_NAME}_test)
  add_executable(${target} ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE EVOLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest_main evoloop_warnings)
  evoloop_add_dds_test(NAME ${ARG_NAME} COMMAND $<TARGET_FILE:${target}> TIMEOUT ${ARG_TIMEOUT})
endfunction()
