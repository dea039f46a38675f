# BURROW_SANITIZE=ON: every target is built with AddressSanitizer (heap/stack/global overflows,
# use-after-free, leaks through LeakSanitizer) and UndefinedBehaviorSanitizer. UBSan does not
# recover (-fno-sanitize-recover=all): the first undefined behaviour aborts the process, so a test
# that hits it fails instead of printing a warning nobody reads. gcc's -fsanitize=undefined leaves
# out float-cast-overflow (a double out of an int's range cast to int is undefined), so it is
# asked for explicitly. Floating-point division by zero is left out on purpose: it is defined by
# IEEE 754, and the code relies on inf/nan there to detect numerical trouble.
# Run options (halt_on_error, detect_leaks, ...) are set by scripts/test-sanitize.sh through
# ASAN_OPTIONS / UBSAN_OPTIONS (docs/hardening.md).
if(BURROW_SANITIZE)
  set(BURROW_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all)
  add_compile_options(${BURROW_SANITIZER_FLAGS} -fno-omit-frame-pointer)
  add_link_options(${BURROW_SANITIZER_FLAGS})
endif()

# BURROW_FUZZ=ON (clang only): every target gets libFuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link) so that the fuzz/ targets see the code they call; the fuzz targets
# link libFuzzer's main (-fsanitize=fuzzer). Use it with BURROW_SANITIZE=ON (scripts/fuzz.sh).
if(BURROW_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
