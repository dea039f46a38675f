// Shared by the libFuzzer targets: the contract every input reader has, and a way to say that a
// property of the reader does not hold (abort, so libFuzzer records the input as a crash).
//
// The contract (docs/hardening.md): bad input ends in burrow::InputError, with a message. Anything
// else is a bug: a crash, a sanitizer report, another exception type escaping, a hang (libFuzzer's
// -timeout), or a property check below failing.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#define FUZZ_CHECK(cond, what)                                                        \
  do {                                                                                \
    if (!(cond)) {                                                                    \
      std::fprintf(stderr, "fuzz check failed: %s (%s:%d): %s\n", #cond, __FILE__,  \
                   __LINE__, std::string(what).c_str());                              \
      std::abort();                                                                   \
    }                                                                                 \
  } while (0)
