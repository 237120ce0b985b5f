# --wedge renders one image per value, tagged with the value.
file(REMOVE ${DIR}/wedge.amplitude0.2.png ${DIR}/wedge.amplitude0.6.png)
execute_process(COMMAND ${FELT} run ${SCRIPT} --wedge amplitude=0.2,0.6 --width 24 --height 16 --set shadowres=8
                        -o ${DIR}/wedge.png RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "wedge failed (${rc}): ${err}")
endif()
foreach(v 0.2 0.6)
  if(NOT EXISTS ${DIR}/wedge.amplitude${v}.png)
    message(FATAL_ERROR "missing ${DIR}/wedge.amplitude${v}.png:\n${err}")
  endif()
endforeach()
