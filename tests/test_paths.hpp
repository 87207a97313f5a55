#pragma once
// Where the tests find the built armkin binary and the source tree. Included in every test
// source (-include, tests/CMakeLists.txt); the paths themselves are compiled into test_paths.cpp
// alone, so that no other test object holds a path of this machine and ccache can reuse them
// in a clone elsewhere.
namespace armkin::testing {
/// Path of the armkin binary of this build.
const char* cli_path();
/// The source tree (the repository root).
const char* source_dir();
}  // namespace armkin::testing

#define ARMKIN_CLI (::armkin::testing::cli_path())
#define ARMKIN_SOURCE_DIR (::armkin::testing::source_dir())
