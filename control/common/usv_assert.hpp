#pragma once
/// USV_ASSERT(cond): programmer-error check for control/ and firmware/.
/// Run-time faults are status values, never asserts. Define USV_ASSERT before including
/// this header to route failures elsewhere (e.g. to a counter on the vessel computer).
#ifndef USV_ASSERT
#include <cassert>
// A macro, not a function: assert() reports the caller's file and line, and vanishes with NDEBUG.
#define USV_ASSERT(cond) assert(cond)  // NOLINT(cppcoreguidelines-macro-usage)
#endif
