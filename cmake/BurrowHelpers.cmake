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

# burrow_include_root(TARGET DIR): TARGET's headers are included as "NAME/x.h", NAME the last part
# of DIR. The include root handed to dependants is a build-tree folder holding only a link NAME ->
# DIR, so a target sees the headers of the layers it links and no others: a wrong-way include
# (the DEM including the ROM, a library including the CLI) fails to compile.
function(burrow_include_root target dir scope)
  get_filename_component(name ${dir} NAME)
  set(root ${PROJECT_BINARY_DIR}/include/${target})
  file(MAKE_DIRECTORY ${root})
  if(NOT EXISTS ${root}/${name})
    file(CREATE_LINK ${dir} ${root}/${name} SYMBOLIC)
  endif()
  target_include_directories(${target} ${scope} ${root})
endfunction()
