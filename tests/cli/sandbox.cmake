# felt run --sandbox DIR: writes inside DIR work; writes outside it (by "..", by an
# absolute path, through a symlink) are refused before anything is written; runaway
# loops stop at the step budget. Output paths are checked before the work: a render to
# a missing folder or with a wrong extension fails at once (the render here would take
# minutes; the test's timeout catches a check made only after it).
set(W ${DIR}/sandbox)
file(REMOVE_RECURSE ${W})
file(MAKE_DIRECTORY ${W}/box ${W}/outside)
file(CREATE_LINK ${W}/outside ${W}/box/link SYMBOLIC)
function(run_expect name expect_rc expect_text script)
  file(WRITE ${W}/box/${name}.felt "${script}")
  execute_process(COMMAND ${FELT} run ${name}.felt --sandbox . ${ARGN} WORKING_DIRECTORY ${W}/box
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL ${expect_rc})
    message(FATAL_ERROR "${name}: exit ${rc}, not ${expect_rc}:\n${out}${err}")
  endif()
  string(FIND "${out}${err}" "${expect_text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${name}: the output does not say '${expect_text}':\n${out}${err}")
  endif()
endfunction()

set(ball "domain d((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.1);\nshape s = ls2shape(sphere((0, 0, 0), 0.5), d);\n")
run_expect(inside 0 "written" "${ball}writeshape(s, \"ball.ply\");\nprint(\"written\");\n")
if(NOT EXISTS ${W}/box/ball.ply)
  message(FATAL_ERROR "the write inside the sandbox did not happen")
endif()
run_expect(dotdot 1 "dotdot.felt:3:1: error: cannot write '../escaped.ply': it is outside the sandbox"
           "${ball}writeshape(s, \"../escaped.ply\");\n")
run_expect(absolute 1 "it is outside the sandbox" "${ball}writeshape(s, \"${W}/outside/abs.ply\");\n")
run_expect(symlink 1 "cannot write 'link/through.ply': it is outside the sandbox" "${ball}writeshape(s, \"link/through.ply\");\n")
run_expect(cache 1 "it is outside the sandbox"
           "domain d((0, 0, 0), (1, 1, 1), (0, 0, 0), 0.5);\nscalarcache c(d);\nwritecache(c, \"../c.vdb\", \"c\");\n")
run_expect(image 1 "it is outside the sandbox"
           "camera cam((0, 0, 4), (0, 0, 0), (0, 1, 0), 40, 8, 6);\nrender(\"../x.png\", cam, scalarfield(1), domain((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.5));\n")
run_expect(output_flag 1 "it is outside the sandbox"
           "camera cam((0, 0, 4), (0, 0, 0), (0, 1, 0), 40, 8, 6);\nrender(\"x.png\", cam, scalarfield(1), domain((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.5));\n"
           -o ../flag.png)
# Dangling links out of the sandbox are not followed: by -o, nor by a frame's name.
file(CREATE_LINK ${W}/outside/dangling.png ${W}/box/dangling.png SYMBOLIC)
file(CREATE_LINK ${W}/outside/frame.0003.png ${W}/box/frame.0003.png SYMBOLIC)
set(tiny "camera cam((0, 0, 4), (0, 0, 0), (0, 1, 0), 40, 8, 6);\nrender(\"x.png\", cam, scalarfield(1), domain((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.5));\n")
run_expect(dangling_output 1 "cannot write 'dangling.png': it is outside the sandbox" "${tiny}" -o dangling.png)
run_expect(dangling_frame 1 "it is outside the sandbox" "${tiny}" -o frame.%04d.png --frame 3)
file(GLOB escaped ${W}/*.ply ${W}/*.png ${W}/*.vdb ${W}/outside/*)
if(escaped)
  message(FATAL_ERROR "files were written outside the sandbox: ${escaped}")
endif()
run_expect(runaway 1 "runaway.felt:2:14: error: stopped after 1000 statements (the step limit)"
           "int i = 0;\nwhile (true) {\n  i += 1;\n}\n" --max-steps 1000)

# Output checks come before the work: this render is 4000x4000 at a tiny step.
set(slow "camera cam((0, 0, 4), (0, 0, 0), (0, 1, 0), 40, 4000, 4000);\nrender(\"@PATH@\", cam, 10 * (1 - length(identity())), domain((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.01), step = 0.0001);\n")
string(REPLACE "@PATH@" "no/such/folder/x.png" missing "${slow}")
run_expect(missing_folder 1 "missing_folder.felt:2:1: error: cannot write 'no/such/folder/x.png': the folder" "${missing}")
string(REPLACE "@PATH@" "x.tiff" tiff "${slow}")
run_expect(bad_extension 1 "cannot write 'x.tiff': the image name must end in .exr or .png" "${tiff}")
# Reads are confined too: an include outside is refused without a word of its text.
file(WRITE ${W}/outside/lib.felt "float shared = 7;\n")
run_expect(read_outside 1 "cannot read included file '/etc/passwd': it is outside the sandbox" "include \"/etc/passwd\";\n")
run_expect(read_allowed 0 "7" "include \"${W}/outside/lib.felt\";\nprint(shared);\n" --allow-read ${W}/outside)
# The time limit stops a builtin that runs far past it (minutes of cache filling).
run_expect(time_limit 1 "time_limit.felt:3:1: error: stopped after 1 s (the time limit)"
           "domain d((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.004);\nscalarcache c(d);\ncachewrite(c, fractalsum(perlin(), 12, 1, 2, 0.5));\n"
           --time-limit 1)
# The sandbox's 1 GiB memory limit gives way only to a valid FELT_MEMORY_LIMIT.
file(WRITE ${W}/box/memory.felt
     "domain d((0, 0, 0), (1, 1, 1), (0, 0, 0), 0.0015);\nscalarcache c(d, storage = \"dense\");\ncachewrite(c, 1.0);\n")
foreach(setting IN ITEMS "" "FELT_MEMORY_LIMIT=banana")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env ${setting} ${FELT} run memory.felt --sandbox . WORKING_DIRECTORY ${W}/box
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 1 OR NOT err MATCHES "needs 1.11 GiB, more than the memory limit of 1.00 GiB")
    message(FATAL_ERROR "'${setting}': the sandbox's memory limit did not hold: exit ${rc}: ${err}")
  endif()
endforeach()
foreach(bad IN ITEMS "--sandbox=" "--allow-read=.")
  execute_process(COMMAND ${FELT} run inside.felt ${bad} WORKING_DIRECTORY ${W}/box RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "'${bad}' was not refused: exit ${rc}: ${err}")
  endif()
endforeach()
execute_process(COMMAND ${FELT} run inside.felt --sandbox ${W}/no_such_dir WORKING_DIRECTORY ${W}/box RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "is not an existing directory")
  message(FATAL_ERROR "a missing sandbox: exit ${rc}: ${err}")
endif()
file(REMOVE_RECURSE ${W})
