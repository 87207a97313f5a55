# The install and package checks of the test suite (tests/CMakeLists.txt), run by ctest as
#   cmake -DMODE=install|deb -DBUILD=<build folder> -DSOURCE=<source folder> -DWORK=<scratch>
#         -DCXX=<compiler> [-DPYTHON=<python3>] -P cmake/test_install.cmake
# install: `cmake --install` into WORK/prefix, then the armkin command from there and the
#          consumer example (examples/consumer, find_package(armkin)) built against it and run.
# deb:     `cpack -G DEB`, its contents and fields checked, the package unpacked into a throw-away
#          root (dpkg -x, no root rights needed), then the same checks against WORK/root/usr, and
#          the Python module imported from there.
cmake_minimum_required(VERSION 3.22)
foreach(var MODE BUILD SOURCE WORK CXX)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "test_install.cmake: pass -D${var}=...")
  endif()
endforeach()

# run(COMMAND...): runs it, fails with its output unless it exits 0; its stdout+stderr in `out`.
macro(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "`${command}` failed (${rc}):\n${out}")
  endif()
endmacro()
function(expect_in text what)
  string(FIND "${text}" "${what}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected '${what}' in:\n${text}")
  endif()
endfunction()

# The armkin command and the consumer against an installed tree under `prefix`.
function(check_prefix prefix)
  # Run from elsewhere than the source and build trees: nothing may be found through them.
  set(elsewhere ${WORK}/cwd)
  file(MAKE_DIRECTORY ${elsewhere})
  execute_process(COMMAND ${prefix}/bin/armkin table WORKING_DIRECTORY ${elsewhere}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "installed `armkin table` failed (${rc}):\n${out}${err}")
  endif()
  expect_in("${out}" "Question 1")
  # `armkin serve` finds its page under <prefix>/share/armkin/viewer (and serves it, or says that
  # three.js is missing there when viewer/setup.sh was not run); it is stopped after 5 s.
  execute_process(COMMAND ${prefix}/bin/armkin serve --port 0 WORKING_DIRECTORY ${elsewhere}
                  TIMEOUT 5 OUTPUT_VARIABLE out ERROR_VARIABLE err)
  expect_in("${err}" "${prefix}/share/armkin/viewer")

  # Installed files name no path of the source or build tree: the CMake files, the binaries.
  file(GLOB_RECURSE cmake_files ${prefix}/lib*/cmake/armkin/*.cmake)
  file(GLOB binaries ${prefix}/bin/armkin ${prefix}/lib*/libarmkin.*)
  foreach(file ${binaries})
    foreach(tree ${SOURCE} ${BUILD})
      string(REGEX REPLACE "([][+.*()^$?|\\\\])" "\\\\\\1" pattern "${tree}")
      file(STRINGS ${file} hits REGEX "${pattern}")
      if(hits)
        list(GET hits 0 first)
        message(FATAL_ERROR "${file} holds the path ${tree}: ${first}")
      endif()
    endforeach()
  endforeach()
  foreach(file ${cmake_files})
    file(READ ${file} text)
    foreach(tree ${SOURCE} ${BUILD})
      string(FIND "${text}" "${tree}" at)
      if(NOT at EQUAL -1)
        message(FATAL_ERROR "${file} names ${tree}")
      endif()
    endforeach()
  endforeach()

  set(consumer ${WORK}/consumer)
  file(REMOVE_RECURSE ${consumer})
  run(${CMAKE_COMMAND} -S ${SOURCE}/examples/consumer -B ${consumer} -DCMAKE_PREFIX_PATH=${prefix}
      -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release)
  run(${CMAKE_COMMAND} --build ${consumer})
  file(COPY_FILE ${SOURCE}/data/robots/ur5.urdf ${elsewhere}/ur5.urdf)
  execute_process(COMMAND ${consumer}/consumer ur5.urdf tool0 WORKING_DIRECTORY ${elsewhere}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the consumer example failed (${rc}):\n${out}${err}")
  endif()
  expect_in("${out}" "ur5.urdf: 6 joints, tip 'tool0' reached again")
  message(STATUS "${prefix}: armkin table, armkin serve and the consumer example work")
endfunction()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
if(MODE STREQUAL "install")
  run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
  check_prefix(${WORK}/prefix)
elseif(MODE STREQUAL "deb")
  run(cpack -G DEB --config ${BUILD}/CPackConfig.cmake -B ${WORK}/package)
  file(GLOB debs ${WORK}/package/*.deb)
  list(LENGTH debs count)
  if(NOT count EQUAL 1)
    message(FATAL_ERROR "expected one .deb in ${WORK}/package, got: ${debs}\n${out}")
  endif()
  run(dpkg-deb -c ${debs})
  set(contents "${out}")
  foreach(path ./usr/bin/armkin ./usr/include/armkin/model.hpp ./usr/include/armkin/ik/numeric.hpp
               /cmake/armkin/armkinConfig.cmake /cmake/armkin/armkinConfigVersion.cmake
               /cmake/armkin/armkinTargets.cmake /libarmkin.
               ./usr/share/armkin/viewer/index.html ./usr/share/armkin/robots/ur5.urdf)
    expect_in("${contents}" "${path}")
  endforeach()
  run(dpkg-deb -f ${debs} Package Version Depends)
  set(fields "${out}")
  foreach(field "Package: armkin" "libeigen3-dev" "libc6")
    expect_in("${fields}" "${field}")
  endforeach()
  if(DEFINED PYTHON AND NOT PYTHON STREQUAL "")
    expect_in("${contents}" "./usr/lib/python3/dist-packages/armkin/__init__.py")
    expect_in("${contents}" "./usr/lib/python3/dist-packages/armkin/_armkin")
    expect_in("${contents}" "./usr/lib/python3/dist-packages/armkin/_armkin.pyi")
    expect_in("${contents}" "./usr/lib/python3/dist-packages/armkin/py.typed")
    expect_in("${fields}" "python3-numpy")
  endif()
  message(STATUS "${debs}:\n${fields}")

  run(dpkg -x ${debs} ${WORK}/root)
  check_prefix(${WORK}/root/usr)
  if(DEFINED PYTHON AND NOT PYTHON STREQUAL "")
    execute_process(COMMAND ${CMAKE_COMMAND} -E env
                            PYTHONPATH=${WORK}/root/usr/lib/python3/dist-packages
                            PYTHONDONTWRITEBYTECODE=1
                            ${PYTHON} -c "import armkin; print(armkin.__file__); print(armkin.robots.rrp().fk([0, 0, 0]))"
                    WORKING_DIRECTORY ${WORK}/cwd
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "import armkin from the unpacked package failed (${rc}):\n${out}${err}")
    endif()
    expect_in("${out}" "${WORK}/root/usr/lib/python3/dist-packages/armkin/__init__.py")
  endif()
else()
  message(FATAL_ERROR "test_install.cmake: MODE must be install or deb, got '${MODE}'")
endif()
