# burrow_add_test(NAME SOURCES... LIBS ... [LABELS ...]): one GoogleTest executable discovered by
# CTest; LABELS go on every test it holds (asan_slow: left out of the sanitizer stage).
function(burrow_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    BURROW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BURROW_CLI="$<TARGET_FILE:burrow>")
  if(ARG_LABELS)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS "${ARG_LABELS}")
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
