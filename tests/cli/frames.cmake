# A frame loop (examples/hotcold.felt at 20^3 cells): --frames A-B, one summary
# line per frame naming its files, a frame's grids appended into one .vdb, and a run
# restarted from a saved frame ending with the same grids as the run straight through.
set(D ${DIR}/frames)
file(REMOVE_RECURSE ${D})
file(MAKE_DIRECTORY ${D}/full ${D}/restart)
set(common --set cellsize=0.5 --set renderevery=0)
function(felt_run out_var)
  execute_process(COMMAND ${FELT} run ${SCRIPT} ${ARGN} ${common} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "felt run ${ARGN} failed (${rc}): ${err}")
  endif()
  set(${out_var} "${err}" PARENT_SCOPE)
endfunction()

felt_run(full --frames 1-6 --set name=${D}/full/hotcold)
felt_run(first --frames 1-3 --set name=${D}/restart/hotcold)
felt_run(rest --frames 4-6 --set name=${D}/restart/hotcold)
foreach(want "frame 4 [######..............] (1 of 3, 33%): " "frame 6 [####################] (3 of 3, 100%): " "wrote ${D}/restart/hotcold.0005.vdb" " resident, peak ")
  string(FIND "${rest}" "${want}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the restarted run's summary lacks '${want}':\n${rest}")
  endif()
endforeach()
string(FIND "${full}" "about" at)
if(at EQUAL -1)
  message(FATAL_ERROR "no estimate of the time left:\n${full}")
endif()

# Every grid of frame 6, from both runs, compared cell by cell.
file(WRITE ${D}/compare.felt "
domain d((-5, -5, -5), (10, 10, 10), (0, 0, 0), 0.5);
string a = \"${D}/full/hotcold.0006.vdb\";
string b = \"${D}/restart/hotcold.0006.vdb\";
float hot = integral(abs(cacheread(readcache(a, \"hot\")) - cacheread(readcache(b, \"hot\"))), d);
float cold = integral(abs(cacheread(readcache(a, \"cold\")) - cacheread(readcache(b, \"cold\"))), d);
vectorfield du = cacheread(readvectorcache(a, \"vel\")) - cacheread(readvectorcache(b, \"vel\"));
print(hot, cold, integral(du * du, d), integral(cacheread(readcache(a, \"hot\")), d) > 1);
")
execute_process(COMMAND ${FELT} run ${D}/compare.felt RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out STREQUAL "0 0 0 true\n")
  message(FATAL_ERROR "the restarted run differs from the run straight through (${rc}): '${out}' ${err}")
endif()

# --frames needs the script's params, and a sensible range.
execute_process(COMMAND ${FELT} run ${SCRIPT} --frames 5-2 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "--frames 5-2 was accepted (${rc}): ${err}")
endif()
file(WRITE ${D}/noframes.felt "print(1);\n")
execute_process(COMMAND ${FELT} run ${D}/noframes.felt --frames 1-3 RESULT_VARIABLE rc ERROR_VARIABLE err)
string(FIND "${err}" "--frames A-B sets params firstframe and lastframe" at)
if(NOT rc EQUAL 2 OR at EQUAL -1)
  message(FATAL_ERROR "--frames on a script without firstframe/lastframe (${rc}): ${err}")
endif()
file(REMOVE_RECURSE ${D})
