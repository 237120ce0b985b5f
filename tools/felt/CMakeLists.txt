add_executable(felt_cli main.cpp demo.cpp)
set_target_properties(felt_cli PROPERTIES OUTPUT_NAME felt RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(felt_cli PRIVATE felt felt_warnings felt_fp CLI11::CLI11)
