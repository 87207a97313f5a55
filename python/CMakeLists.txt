# The Python package armkin: the extension module _armkin (pybind11, numpy at run time) and the
# pure-Python files of python/armkin/, assembled in <build>/python/armkin/. Built when
# ARMKIN_BUILD_PYTHON is ON; `cmake --install <build> --component python` installs the package
# into ARMKIN_PYTHON_INSTALL_DIR (the interpreter's user site-packages by default).

# Debian's interpreter when there is one: numpy, pybind11 and pytest come from apt for it (a
# python3 found first on PATH, e.g. pyenv's, may lack them). Override with -DPython3_EXECUTABLE=...
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the armkin module")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)  # Debian: pybind11-dev
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
                RESULT_VARIABLE ARMKIN_NUMPY_MISSING OUTPUT_QUIET ERROR_QUIET)
if(ARMKIN_NUMPY_MISSING)
  message(FATAL_ERROR "armkin Python module: ${Python3_EXECUTABLE} cannot import numpy "
                      "(Debian: apt-get install python3-numpy)")
endif()

# The extension links the static armkin library, which is position-independent for it (and for
# any shared library that links it) in every build: see the top-level CMakeLists.txt.

set(ARMKIN_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/armkin)
# One file per line, sorted.
set(ARMKIN_PYTHON_SOURCES
  src/arrays.cpp
  src/batch.cpp
  src/bind_dynamics.cpp
  src/bind_ik.cpp
  src/bind_io.cpp
  src/bind_model.cpp
  src/bind_motion.cpp
  src/bind_pose.cpp
  src/bind_robot.cpp
  src/module.cpp
  src/robot.cpp
  src/signatures.cpp
)
pybind11_add_module(armkin_python MODULE ${ARMKIN_PYTHON_SOURCES})
set_target_properties(armkin_python PROPERTIES
  OUTPUT_NAME _armkin
  LIBRARY_OUTPUT_DIRECTORY ${ARMKIN_PYTHON_PACKAGE_DIR})
target_link_libraries(armkin_python PRIVATE armkin::armkin fmt::fmt)
target_compile_definitions(armkin_python PRIVATE ARMKIN_VERSION="${PROJECT_VERSION}")
target_compile_options(armkin_python PRIVATE ${ARMKIN_WARNINGS})

# The pure-Python files, the extension's type stub (_armkin.pyi, written by tools/make_stub.py)
# and the py.typed marker, copied next to the extension on every build and installed with it.
file(GLOB ARMKIN_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/armkin/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/armkin/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/armkin/py.typed)
set(ARMKIN_PYTHON_COPIES)
foreach(file ${ARMKIN_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${ARMKIN_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file}
                             ${ARMKIN_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${file})
  list(APPEND ARMKIN_PYTHON_COPIES ${ARMKIN_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(armkin_python_files ALL DEPENDS ${ARMKIN_PYTHON_COPIES})
add_dependencies(armkin_python armkin_python_files)

if(NOT ARMKIN_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -m site --user-site
                  OUTPUT_VARIABLE ARMKIN_PYTHON_USER_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
set(ARMKIN_PYTHON_INSTALL_DIR "${ARMKIN_PYTHON_USER_SITE}" CACHE PATH
    "Where `cmake --install <build> --component python` puts the armkin package")
install(TARGETS armkin_python LIBRARY DESTINATION ${ARMKIN_PYTHON_INSTALL_DIR}/armkin
        COMPONENT python EXCLUDE_FROM_ALL)
install(FILES ${ARMKIN_PYTHON_FILES} DESTINATION ${ARMKIN_PYTHON_INSTALL_DIR}/armkin
        COMPONENT python EXCLUDE_FROM_ALL)
# The same package for the Debian package (cmake/package.cmake): <prefix>/lib/python3/dist-packages,
# where Debian's python3 looks, relative to the install prefix.
set(ARMKIN_PYTHON_SYSTEM_DIR lib/python3/dist-packages/armkin)
install(TARGETS armkin_python LIBRARY DESTINATION ${ARMKIN_PYTHON_SYSTEM_DIR}
        COMPONENT python_system EXCLUDE_FROM_ALL)
install(FILES ${ARMKIN_PYTHON_FILES} DESTINATION ${ARMKIN_PYTHON_SYSTEM_DIR}
        COMPONENT python_system EXCLUDE_FROM_ALL)
set(ARMKIN_PYTHON_VERSION ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR} PARENT_SCOPE)

# pytest on python/tests (one ctest entry per file) and the Python examples, against the package
# in the build tree. No bytecode or pytest cache is written into the source tree.
if(ARMKIN_BUILD_TESTS)
  set(ARMKIN_PYTHON_TEST_ENV "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
  if(ARMKIN_SANITIZE)
    # The interpreter is not instrumented: load the sanitizer runtimes first, and leave leak
    # checking off (CPython keeps its objects alive until exit by design).
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE ARMKIN_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
                    OUTPUT_VARIABLE ARMKIN_LIBUBSAN OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND ARMKIN_PYTHON_TEST_ENV "LD_PRELOAD=${ARMKIN_LIBASAN}:${ARMKIN_LIBUBSAN}"
         "ASAN_OPTIONS=detect_leaks=0")
  endif()
  file(GLOB ARMKIN_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test ${ARMKIN_PYTHON_TESTS})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${ARMKIN_PYTHON_TEST_ENV}"
                                                   TIMEOUT 300)
  endforeach()
  file(GLOB ARMKIN_PYTHON_EXAMPLES CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/examples/py/[0-9][0-9]_*.py)
  foreach(example ${ARMKIN_PYTHON_EXAMPLES})
    get_filename_component(name ${example} NAME_WE)
    add_test(NAME example.py.${name} COMMAND ${Python3_EXECUTABLE} ${example})
    set_tests_properties(example.py.${name} PROPERTIES ENVIRONMENT "${ARMKIN_PYTHON_TEST_ENV}"
                                                       TIMEOUT 120)
  endforeach()
endif()
