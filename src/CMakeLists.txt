# libfelt: the field engine, grids, noise and I/O.
add_library(felt STATIC
  util/error.cpp util/memory_limit.cpp util/large_stack.cpp util/parallel.cpp util/atomic_file.cpp
  math/domain.cpp math/rotation.cpp
  field/node.cpp field/field.cpp field/derivative.cpp field/ssa.cpp field/lower.cpp
  field/eval_batch.cpp field/evaluate.cpp
  grid/grid_data.cpp grid/sampler.cpp grid/cache.cpp grid/vdb_io.cpp
  noise/perlin.cpp noise/worley.cpp noise/noise_source.cpp noise/noise_fields.cpp
  image/png_io.cpp
)
target_include_directories(felt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(felt
  PUBLIC TBB::tbb Threads::Threads
  PRIVATE felt_warnings felt_fp felt_sanitize OpenVDB::openvdb PNG::PNG)
target_link_libraries(felt INTERFACE felt_sanitize)
