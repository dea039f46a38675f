# libFuzzer targets (clang only), built with -DBURROW_FUZZ=ON: scripts/fuzz.sh configures
# build-fuzz with clang, ASan and UBSan, builds these and runs each for a bounded time
# (docs/hardening.md). Seed corpora: fuzz/corpus/<target>/ (scenes, summaries, specs, datasets).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BURROW_FUZZ needs clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "-DCMAKE_C_COMPILER=clang (scripts/fuzz.sh does)")
endif()

# burrow_add_fuzzer(NAME SOURCE LIBS...): one libFuzzer executable
function(burrow_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

burrow_add_fuzzer(fuzz_scene fuzz_scene.cpp burrow::common)
burrow_add_fuzzer(fuzz_summary fuzz_summary.cpp burrow::common)
burrow_add_fuzzer(fuzz_gravity fuzz_gravity.cpp burrow::common)
burrow_add_fuzzer(fuzz_dataset fuzz_dataset.cpp burrow::common)
burrow_add_fuzzer(fuzz_specs fuzz_specs.cpp burrow::calibration burrow::rom)
