# The `felt` Python package, built into ${PROJECT_BINARY_DIR}/python/felt: the
# extension `_felt` (pybind11 over the layers) beside the package's Python files and
# the type stubs generated from the builtin registry. PYTHONPATH=build/python.
set(FELT_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/felt)
pybind11_add_module(felt_python MODULE NO_EXTRAS
  src/module.cpp src/values.cpp src/fields.cpp src/grids.cpp src/scene.cpp src/calls.cpp src/scripts.cpp src/unlocked.cpp)
set_target_properties(felt_python PROPERTIES OUTPUT_NAME _felt LIBRARY_OUTPUT_DIRECTORY ${FELT_PYTHON_DIR})
target_link_libraries(felt_python PRIVATE felt felt_cli_main felt_warnings felt_fp Python3::NumPy)
# The layers' symbols stay inside the module.
target_link_options(felt_python PRIVATE -Wl,--exclude-libs,ALL)

# Under the sanitizers python3 (not instrumented) must load their runtimes first;
# CPython keeps objects alive at exit by design, so leaks are not checked in Python, and
# allocations made before the preloaded runtime took over new/delete would read as
# mismatched, so that check is off there too (the C++ tests keep both).
set(FELT_PYTHON_PRELOAD "" CACHE INTERNAL "")
set(python_env PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1)
if(FELT_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(FELT_PYTHON_PRELOAD "${asan_runtime}:${ubsan_runtime}" CACHE INTERNAL "")
  list(APPEND python_env LD_PRELOAD=${FELT_PYTHON_PRELOAD} ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0)
endif()

set(package_files __init__.py __main__.py _wrappers.py py.typed)
set(package_outputs "")
foreach(f IN LISTS package_files)
  add_custom_command(OUTPUT ${FELT_PYTHON_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/felt/${f} ${FELT_PYTHON_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/felt/${f})
  list(APPEND package_outputs ${FELT_PYTHON_DIR}/${f})
endforeach()
# Stubs for editors, from the registry of the module just built.
add_custom_command(OUTPUT ${FELT_PYTHON_DIR}/__init__.pyi
  COMMAND ${CMAKE_COMMAND} -E env ${python_env} ${Python3_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/gen_stubs.py ${FELT_PYTHON_DIR}/__init__.pyi
  DEPENDS felt_python ${package_outputs} ${CMAKE_CURRENT_SOURCE_DIR}/gen_stubs.py
  COMMENT "Generating the felt type stubs")
add_custom_target(felt_python_package ALL DEPENDS ${package_outputs} ${FELT_PYTHON_DIR}/__init__.pyi)
