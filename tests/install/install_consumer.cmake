# FELT as an installed library: installs the build into a scratch prefix, checks that
# felt/felt.h includes no header of a dependency nor the interpreter's, then builds the
# C++ quick start of docs/engine.md as a project of its own with find_package(felt) and
# runs it. Arguments: BUILD (the build tree), DIR (scratch), DOC (docs/engine.md),
# CXX (the compiler), GENERATOR.
file(REMOVE_RECURSE ${DIR})
set(prefix ${DIR}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix} OUTPUT_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
foreach(file include/felt/felt.h lib/cmake/felt/felt-config.cmake lib/cmake/felt/felt-config-version.cmake)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install has no ${file}")
  endif()
endforeach()

# Every header felt/felt.h pulls in, as the compiler lists them (-H).
execute_process(COMMAND ${CXX} -std=c++20 -fsyntax-only -H -I${prefix}/include -I${prefix}/include/felt
                        -x c++ ${prefix}/include/felt/felt.h
                RESULT_VARIABLE rc ERROR_VARIABLE headers)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "felt/felt.h does not compile on its own from the install:\n${headers}")
endif()
if(headers MATCHES "(tbb|oneapi|openvdb|OpenEXR|Imath|fftw3|png\\.h|lang/interpreter\\.h)")
  message(FATAL_ERROR "felt/felt.h includes ${CMAKE_MATCH_1}, a header programs using FELT should not need:\n${headers}")
endif()

# The consumer: the quick start's CMakeLists.txt and quickstart.cpp, from the doc.
file(READ ${DOC} text)
string(FIND "${text}" "## C++ quick start" start)
if(start LESS 0)
  message(FATAL_ERROR "${DOC} has no C++ quick start")
endif()
string(SUBSTRING "${text}" ${start} -1 text)
function(fenced_block fence out)
  string(FIND "${text}" "```${fence}\n" open)
  if(open LESS 0)
    message(FATAL_ERROR "the quick start has no ${fence} block")
  endif()
  string(LENGTH "```${fence}\n" skip)
  math(EXPR open "${open} + ${skip}")
  string(SUBSTRING "${text}" ${open} -1 rest)
  string(FIND "${rest}" "```" close)
  string(SUBSTRING "${rest}" 0 ${close} body)
  set(${out} "${body}" PARENT_SCOPE)
endfunction()
fenced_block(cmake lists)
fenced_block(cpp source)
file(WRITE ${DIR}/src/CMakeLists.txt "${lists}")
file(WRITE ${DIR}/src/quickstart.cpp "${source}")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${DIR}/src -B ${DIR}/build -G ${GENERATOR}
                        -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
                        "-DCMAKE_CXX_FLAGS=-Wall -Wextra -Werror"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${DIR}/build RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${DIR}/build/quickstart WORKING_DIRECTORY ${DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the quick start failed (${rc}):\n${out}\n${err}")
endif()
# What it prints: the exact gradient -p/|p| at (0.6, 0, 0.8), the cache within a cell's
# error of the field, and a render whose bounds are partly empty space.
foreach(line "gradient -0.600000 -0.000000 -0.800000|gradient -0.600000 0.000000 -0.800000"
             "cache error below 0.01: yes" "rendered 96x72, [1-9][0-9]?% of the bounds proven empty")
  if(NOT out MATCHES "${line}")
    message(FATAL_ERROR "the quick start printed:\n${out}\nexpected a line matching ${line}")
  endif()
endforeach()
foreach(file density.vdb cloud.png)
  if(NOT EXISTS ${DIR}/${file})
    message(FATAL_ERROR "the quick start wrote no ${file}")
  endif()
endforeach()
file(REMOVE_RECURSE ${DIR})
