# The `felt` Python package, built into ${PROJECT_BINARY_DIR}/python/felt: the
# extension `_felt` (pybind11 over the layers) beside the package's Python files and
# the type stubs generated from the builtin registry. PYTHONPATH=build/python.
set(FELT_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/felt)
pybind11_add_module(felt_python MODULE NO_EXTRAS
  src/module.cpp src/values.cpp src/fields.cpp src/grids.cpp src/scene.cpp src/calls.cpp src/scripts.cpp)
set_target_properties(felt_python PROPERTIES OUTPUT_NAME _felt LIBRARY_OUTPUT_DIRECTORY ${FELT_PYTHON_DIR})
target_link_libraries(felt_python PRIVATE felt felt_cli_main felt_warnings felt_fp Python3::NumPy)
# The layers' symbols stay inside the module.
target_link_options(felt_python PRIVATE -Wl,--exclude-libs,ALL)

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
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
          ${Python3_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/gen_stubs.py ${FELT_PYTHON_DIR}/__init__.pyi
  DEPENDS felt_python ${package_outputs} ${CMAKE_CURRENT_SOURCE_DIR}/gen_stubs.py
  COMMENT "Generating the felt type stubs")
add_custom_target(felt_python_package ALL DEPENDS ${package_outputs} ${FELT_PYTHON_DIR}/__init__.pyi)
