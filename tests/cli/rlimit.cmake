# The memory guard reads the limits the process really has: under an address-space
# rlimit of 2 GB (ulimit -v, as a batch queue sets), a 1.8 GB dense cache is refused with the
# limit it was measured against (80% of 2000000 KiB), not left to fail inside malloc.
file(REMOVE_RECURSE ${DIR}/rlimit)
file(MAKE_DIRECTORY ${DIR}/rlimit)
file(WRITE ${DIR}/rlimit/big.felt "domain d((0, 0, 0), (1, 1, 1), (0, 0, 0), 0.0013);\nscalarcache c(d, storage = \"dense\");\nprint(c);\n")
execute_process(COMMAND sh -c "ulimit -v 2000000 && exec \"$0\" run big.felt" ${FELT}
                WORKING_DIRECTORY ${DIR}/rlimit RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "exit ${rc}, not 1:\n${err}")
endif()
string(FIND "${err}" "big.felt:2:13: error: a scalarcache over 769x769x769 cells" at1)
string(FIND "${err}" "more than the memory limit of 1.53 GiB" at2)
if(at1 EQUAL -1 OR at2 EQUAL -1)
  message(FATAL_ERROR "the message does not name the cache and the rlimit's share:\n${err}")
endif()
file(REMOVE_RECURSE ${DIR}/rlimit)
