#include "test_paths.hpp"

namespace armkin::testing {

const char* cli_path() {
  return ARMKIN_TEST_CLI_PATH;
}
const char* source_dir() {
  return ARMKIN_TEST_SOURCE_DIR;
}

}  // namespace armkin::testing
