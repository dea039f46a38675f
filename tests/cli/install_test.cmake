# install_test: `cmake --install` to a temporary prefix, then `P/bin/burrow paper` run from another
# directory must succeed on the installed files and name them; the build-tree binary run from that
# directory must name the checkout. Run by CTest (tests/cli/CMakeLists.txt) with BUILD_DIR,
# SOURCE_DIR and BUILD_BURROW set.
foreach(var BUILD_DIR SOURCE_DIR BUILD_BURROW)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_test.cmake: -D${var}=... is required")
  endif()
endforeach()

string(RANDOM LENGTH 8 tag)
set(work "/tmp/burrow_install_test_${tag}")
set(prefix "${work}/prefix")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}/elsewhere")

function(check_run what out_var)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=BURROW_DATA_DIR ${ARGN}
                  WORKING_DIRECTORY "${work}/elsewhere"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: exit status ${rc}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  set(${out_var} "${out}${err}" PARENT_SCOPE)
endfunction()

# the install itself
check_run("cmake --install" ignored ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(f bin/burrow share/burrow/scenes/paper.toml share/burrow/data/wang2024.json
          share/burrow/data/calibrated/wang2024.toml)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "cmake --install did not install ${prefix}/${f}")
  endif()
endforeach()

# the installed tool from another directory: the installed data, the shipped calibrated parameters
check_run("installed burrow paper" out "${prefix}/bin/burrow" paper --no-plots --out "${work}/paper_installed")
file(REAL_PATH "${prefix}/share/burrow" share)
string(FIND "${out}" "installed data in ${share}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "installed burrow paper does not name ${share}:\n${out}")
endif()
string(FIND "${out}" "${share}/data/calibrated/wang2024.toml" at)
if(at EQUAL -1)
  message(FATAL_ERROR "installed burrow paper did not use ${share}/data/calibrated/wang2024.toml:\n${out}")
endif()
if(NOT EXISTS "${work}/paper_installed/summary.json")
  message(FATAL_ERROR "installed burrow paper wrote no ${work}/paper_installed/summary.json")
endif()

# the build-tree binary from the same directory: the checkout it was built from
check_run("build-tree burrow paper" out "${BUILD_BURROW}" paper --no-plots --out "${work}/paper_build")
string(FIND "${out}" "the checkout ${SOURCE_DIR}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "build-tree burrow paper does not name the checkout ${SOURCE_DIR}:\n${out}")
endif()

file(REMOVE_RECURSE "${work}")
message(STATUS "install_test: installed tool and build-tree tool both found their data")
