# The default scene, compiled in so `felt` with no arguments needs no data files.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/examples/pyroclastic_sphere.felt
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp -DFUNCTION=default_scene_source
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/examples/pyroclastic_sphere.felt ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMENT "Embedding the default scene")
add_executable(felt_cli main.cpp demo.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp)
set_target_properties(felt_cli PROPERTIES OUTPUT_NAME felt RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(felt_cli PRIVATE felt felt_warnings felt_fp CLI11::CLI11)
