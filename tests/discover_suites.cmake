# Run after shadelab_tests links (tests/CMakeLists.txt): lists the binary's GoogleTest tests and
# writes CTEST_FILE, one ctest test per test suite (--gtest_filter=SUITE.*), each with COST its
# number of tests so that ctest starts the larger suites first.
#
# A suite, not a test, per process: a GPU test's own work is often less than a process's start
# (the Vulkan instance, the validation layer, lavapipe's device and pipelines), which the tests of
# a suite then share; the output still names every test that failed. Skipped tests count as
# passed (no SKIP_REGULAR_EXPRESSION: a skip in a suite never hides a failure beside it).
#
# Inputs: TEST_EXECUTABLE, CTEST_FILE, WORKING_DIRECTORY, ENVIRONMENT (entries separated by '|').
execute_process(COMMAND "${TEST_EXECUTABLE}" --gtest_list_tests
                OUTPUT_VARIABLE listing ERROR_VARIABLE errors RESULT_VARIABLE status TIMEOUT 120)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} --gtest_list_tests failed (${status}):\n${listing}${errors}")
endif()
string(REPLACE "|" ";" environment "${ENVIRONMENT}")
string(REPLACE "\n" ";" lines "${listing}")
set(suites "")
foreach(line IN LISTS lines)
  if(line MATCHES "^([A-Za-z0-9_/]+)\\.( .*)?$")  # "Suite." (and "  # TypeParam = ..." for typed suites)
    set(suite "${CMAKE_MATCH_1}")
    list(APPEND suites "${suite}")
    set(count_${suite} 0)
  elseif(line MATCHES "^  [A-Za-z0-9_/]+" AND suite)
    math(EXPR count_${suite} "${count_${suite}} + 1")
  endif()
endforeach()
if(NOT suites)
  message(FATAL_ERROR "${TEST_EXECUTABLE} --gtest_list_tests listed no test suite:\n${listing}")
endif()
set(content "")
foreach(suite IN LISTS suites)
  string(APPEND content "add_test([=[${suite}]=] [==[${TEST_EXECUTABLE}]==] [==[--gtest_filter=${suite}.*]==])\n")
  string(APPEND content "set_tests_properties([=[${suite}]=] PROPERTIES WORKING_DIRECTORY [==[${WORKING_DIRECTORY}]==]")
  string(APPEND content " COST ${count_${suite}} ENVIRONMENT")
  foreach(entry IN LISTS environment)
    string(APPEND content " [==[${entry}]==]")
  endforeach()
  string(APPEND content ")\n")
endforeach()
file(WRITE "${CTEST_FILE}" "${content}")
