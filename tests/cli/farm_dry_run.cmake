# felt farm --dry-run writes the job's scripts and prints its sbatch lines (no Slurm
# needed); bad usage exits 2.
set(D ${DIR}/farm-dry)
file(REMOVE_RECURSE ${D})
file(MAKE_DIRECTORY ${D})  # the image's folder: a task writing into a missing one is refused
execute_process(COMMAND ${FELT} farm ${SCRIPT} --strips 2 -o ${D}/c.exr --dir ${D}/job --set width=40 --dry-run
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err MATCHES "--array=0-1" OR NOT err MATCHES "--dependency=afterok")
  message(FATAL_ERROR "dry run (${rc}): ${err}")
endif()
file(READ ${D}/job/task.sh task)
if(NOT task MATCHES "1\\) args=\\('--strip' '1/2'\\)" OR NOT task MATCHES "'--set' 'width=40'")
  message(FATAL_ERROR "task.sh:\n${task}")
endif()
file(READ ${D}/job/assemble.sh assemble)
if(NOT assemble MATCHES "'assemble' '-o' '${D}/c.exr' '${D}/c.strip0of2.exr' '${D}/c.strip1of2.exr'")
  message(FATAL_ERROR "assemble.sh:\n${assemble}")
endif()
foreach(bad "--strips;2" "--strips;2;-o;${D}/c.png" "--wedge;=1" "--frames;3-1")
  execute_process(COMMAND ${FELT} farm ${SCRIPT} ${bad} --dir ${D}/bad --dry-run RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "farm ${bad} gave ${rc}: ${err}")
  endif()
endforeach()
# Tasks felt run would refuse are refused before anything is written or submitted: the
# whole job is checked as felt check sees it, with the run's own argument rules.
file(MAKE_DIRECTORY ${D}/scripts)
file(WRITE ${D}/scripts/broken.felt "float x = ;\n")
set(R ${D}/refused)
foreach(case "no such file|${D}/scripts/missing.felt;--wedge;width=40;--dir;${R}"
             "broken.felt:1:11: error|${D}/scripts/broken.felt;--wedge;width=40;--dir;${R}"
             "the script has no param 'nosuch'|${SCRIPT};--wedge;width=40;--set;nosuch=1;--dir;${R}"
             "--set needs name=value|${SCRIPT};--wedge;width=40;--set;novalue;--dir;${R}"
             "cannot be part of a file name|${SCRIPT};--wedge;width=40,a/b;--dir;${R}"
             "must end in .exr or .png|${SCRIPT};--wedge;width=40;-o;${D}/x.tiff;--dir;${R}"
             "does not exist|${SCRIPT};--wedge;width=40;-o;${D}/no/such/folder/x.exr;--dir;${R}"
             "splits into at most 4 strips, not 10|${SCRIPT};--strips;10;-o;${D}/c.exr;--height;50;--dir;${R}"
             "control characters|${SCRIPT};--wedge;width=40;--dir;${R}\nname")
  string(REGEX REPLACE "\\|.*" "" expect "${case}")
  string(REGEX REPLACE "^[^|]*\\|" "" args "${case}")
  execute_process(COMMAND ${FELT} farm ${args} --dry-run RESULT_VARIABLE rc ERROR_VARIABLE err)
  file(GLOB written ${D}/refused*)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "${expect}" OR written)
    message(FATAL_ERROR "farm ${args}: exit ${rc}, wrote '${written}': no refusal saying '${expect}':\n${err}")
  endif()
endforeach()
# A % of the folder's own reaches sbatch --output as %%, which Slurm reads as one %.
execute_process(COMMAND ${FELT} farm ${SCRIPT} --wedge width=40,41 --dir ${D}/100%j --dry-run
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err MATCHES "--output='${D}/100%%j/logs/task-%a.log'")
  message(FATAL_ERROR "a % in the folder (${rc}): ${err}")
endif()
file(REMOVE_RECURSE ${D})
