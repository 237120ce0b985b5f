# find_package(felt): the imported target felt::felt, FELT's shared library with its
# public headers (felt/felt.h). Its dependencies are the library's own needed libraries,
# so nothing else is to be found here.
include("${CMAKE_CURRENT_LIST_DIR}/felt-targets.cmake")
