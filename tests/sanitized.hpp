#pragma once
// ARMKIN_SANITIZED: defined when this test binary is built with AddressSanitizer,
// ThreadSanitizer or MemorySanitizer (g++ defines __SANITIZE_*__, clang answers __has_feature).
// Tests that interpose malloc skip then; tests sized for an uninstrumented build shrink.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ARMKIN_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define ARMKIN_SANITIZED 1
#endif
#endif
