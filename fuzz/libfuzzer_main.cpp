// The libFuzzer entry of one fuzz target, chosen at compile time by ARMKIN_FUZZ_TARGET (a
// function of fuzz_targets.hpp). A broken invariant or any escaping exception aborts, so that
// libFuzzer saves the input (crash-<sha1>) and prints what broke.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "fuzz_targets.hpp"

#ifndef ARMKIN_FUZZ_TARGET
#error "define ARMKIN_FUZZ_TARGET to one of the functions of fuzz_targets.hpp"
#endif

// urdfdom leaks the links of a cyclic URDF it rejects (a shared_ptr cycle through child_links):
// that leak is urdfdom's, not armkin's (tests/test_urdf.cpp says the same to its LeakSanitizer).
extern "C" const char* __lsan_default_suppressions() {
  return "leak:liburdfdom_model.so\n";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    armkin::fuzz::ARMKIN_FUZZ_TARGET(data, size);
  } catch (const armkin::fuzz::InvariantViolation& e) {
    std::fprintf(stderr, "armkin fuzz: invariant broken: %s\n", e.what());
    std::abort();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armkin fuzz: exception escaped: %s\n", e.what());
    std::abort();
  }
  return 0;
}
