# felt run --strip K/N renders strips of an image; felt assemble joins them into the very
# file the whole render writes (the same pixels, bit for bit), in any order, and refuses
# a missing or repeated strip.
set(D ${DIR}/strips)
file(REMOVE_RECURSE ${D})
file(MAKE_DIRECTORY ${D})
execute_process(COMMAND ${FELT} run ${SCRIPT} -o ${D}/whole.exr RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the whole render failed (${rc}): ${err}")
endif()
foreach(k 0 1 2)
  execute_process(COMMAND ${FELT} run ${SCRIPT} -o ${D}/cloud.exr --strip ${k}/3 RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT EXISTS ${D}/cloud.strip${k}of3.exr)
    message(FATAL_ERROR "strip ${k}/3 failed (${rc}): ${err}")
  endif()
endforeach()
execute_process(COMMAND ${FELT} assemble -o ${D}/joined.exr ${D}/cloud.strip2of3.exr ${D}/cloud.strip0of3.exr
                        ${D}/cloud.strip1of3.exr RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "assemble failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${D}/whole.exr ${D}/joined.exr RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "the assembled strips differ from the whole render")
endif()
# A missing or repeated strip is refused. Strips say which render and split they are:
# strips of another render (here, another step) of the same size, a mix of a 2-way and
# a 4-way split that covers every row once, and a whole image are refused; so is an
# output that is one of the strips.
file(MAKE_DIRECTORY ${D}/other)
foreach(args "-o;${D}/other/cloud.exr;--step;0.05;--strip;1/3" "-o;${D}/other/cloud.exr;--strip;0/2"
             "-o;${D}/other/cloud.exr;--strip;2/4" "-o;${D}/other/cloud.exr;--strip;3/4")
  execute_process(COMMAND ${FELT} run ${SCRIPT} ${args} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${args} failed (${rc}): ${err}")
  endif()
endforeach()
foreach(case "no strip holds row|cloud.strip0of3.exr;cloud.strip1of3.exr"
             "is in both|cloud.strip0of3.exr;cloud.strip0of3.exr;cloud.strip1of3.exr;cloud.strip2of3.exr"
             "another render|cloud.strip0of3.exr;other/cloud.strip1of3.exr;cloud.strip2of3.exr"
             "is strip 2 of 4|other/cloud.strip0of2.exr;other/cloud.strip2of4.exr;other/cloud.strip3of4.exr"
             "does not say which render and strip|whole.exr")
  string(REGEX REPLACE "\\|.*" "" expect "${case}")
  string(REGEX REPLACE "^[^|]*\\|" "" files "${case}")
  list(TRANSFORM files PREPEND ${D}/)
  execute_process(COMMAND ${FELT} assemble -o ${D}/bad.exr ${files} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc EQUAL 0 OR EXISTS ${D}/bad.exr OR NOT err MATCHES "${expect}")
    message(FATAL_ERROR "assemble of ${files}: exit ${rc}, not an error saying '${expect}': ${err}")
  endif()
endforeach()
file(COPY_FILE ${D}/cloud.strip0of3.exr ${D}/kept.exr)
execute_process(COMMAND ${FELT} assemble -o ${D}/cloud.strip0of3.exr ${D}/cloud.strip0of3.exr ${D}/cloud.strip1of3.exr
                        ${D}/cloud.strip2of3.exr RESULT_VARIABLE rc ERROR_VARIABLE err)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${D}/kept.exr ${D}/cloud.strip0of3.exr RESULT_VARIABLE same)
if(rc EQUAL 0 OR NOT same EQUAL 0 OR NOT err MATCHES "would replace its strip")
  message(FATAL_ERROR "assemble -o onto one of its strips: exit ${rc}: ${err}")
endif()
execute_process(COMMAND ${FELT} run ${SCRIPT} -o ${D}/cloud.png --strip 0/3 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "strips of an EXR image")
  message(FATAL_ERROR "a PNG strip was accepted (${rc}): ${err}")
endif()
# volpath strips carry their AOV layers (adaptive sampling included), and the denoiser
# runs when they are joined: the same file again as the whole, denoised render.
file(MAKE_DIRECTORY ${D}/volpath)
set(vp --set integrator=volpath --set denoise=true)
execute_process(COMMAND ${FELT} run ${SCRIPT} ${vp} -o ${D}/volpath/whole.exr RESULT_VARIABLE rc ERROR_VARIABLE err)
foreach(k 0 1)
  execute_process(COMMAND ${FELT} run ${SCRIPT} ${vp} -o ${D}/volpath/cloud.exr --strip ${k}/2
                  RESULT_VARIABLE rk ERROR_VARIABLE err)
  math(EXPR rc "${rc} + ${rk}")
endforeach()
execute_process(COMMAND ${FELT} assemble -o ${D}/volpath/joined.exr ${D}/volpath/cloud.strip1of2.exr
                        ${D}/volpath/cloud.strip0of2.exr RESULT_VARIABLE rk ERROR_VARIABLE err)
math(EXPR rc "${rc} + ${rk}")
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${D}/volpath/whole.exr ${D}/volpath/joined.exr
                RESULT_VARIABLE same)
file(READ ${D}/volpath/joined.exr head LIMIT 2000 HEX)
string(HEX "albedo.R" albedo)
string(TOLOWER "${albedo}" albedo)
string(HEX "noisy.R" noisy)
string(TOLOWER "${noisy}" noisy)
if(NOT rc EQUAL 0 OR NOT same EQUAL 0 OR NOT head MATCHES "${albedo}" OR NOT head MATCHES "${noisy}")
  message(FATAL_ERROR "volpath strips with their layers did not assemble into the whole render (${rc}, ${same}): ${err}")
endif()
file(REMOVE_RECURSE ${D})
