# The default scene, compiled in so `felt` with no arguments needs no data files.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/examples/pyroclastic_sphere.felt
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp -DFUNCTION=default_scene_source
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/examples/pyroclastic_sphere.felt ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMENT "Embedding the default scene")
# The command line as a library: the executable and the Python module (python3 -m felt).
add_library(felt_cli_main STATIC cli.cpp demo.cpp farm.cpp phase_plot.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp)
target_include_directories(felt_cli_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(felt_cli_main PRIVATE felt_warnings felt_fp CLI11::CLI11 PUBLIC felt)
add_executable(felt_cli main.cpp)
set_target_properties(felt_cli PROPERTIES OUTPUT_NAME felt RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(felt_cli PRIVATE felt_cli_main felt_warnings)
