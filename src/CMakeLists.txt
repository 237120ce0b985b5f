# libfelt: the field engine, grids, noise and I/O.
add_library(felt STATIC
  util/error.cpp util/memory_limit.cpp util/large_stack.cpp util/parallel.cpp util/atomic_file.cpp util/progress.cpp
  math/domain.cpp math/rotation.cpp
  field/node.cpp field/field.cpp field/derivative.cpp field/ssa.cpp field/lower.cpp
  field/eval_batch.cpp field/eval_interval.cpp field/evaluate.cpp
  grid/grid_data.cpp grid/grid_bounds.cpp grid/sampler.cpp grid/cache.cpp grid/grid_leaf.cpp grid/vdb_io.cpp
  noise/perlin.cpp noise/worley.cpp noise/noise_source.cpp noise/noise_fields.cpp noise/fft_noise.cpp
  image/png_io.cpp
  render/phase.cpp render/camera.cpp render/image.cpp render/renderer.cpp render/empty_space.cpp
  geom/mesh.cpp geom/mesh_io.cpp geom/levelset_mesh.cpp geom/splat.cpp
  lang/source.cpp lang/lexer.cpp lang/parser.cpp lang/types.cpp lang/checker.cpp lang/builtins.cpp
  lang/interpreter.cpp lang/param_value.cpp lang/driver.cpp lang/builtins_render.cpp lang/builtins_shape.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/stdlib_data.cpp
)

# The standard library written in FELT, compiled into the library.
file(GLOB FELT_STDLIB_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/felt/*.felt)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/stdlib_data.cpp
  COMMAND ${CMAKE_COMMAND} -DLIB_DIR=${PROJECT_SOURCE_DIR}/lib/felt -DOUT=${CMAKE_CURRENT_BINARY_DIR}/stdlib_data.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_stdlib.cmake
  DEPENDS ${FELT_STDLIB_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_stdlib.cmake
  COMMENT "Embedding the FELT standard library")
target_include_directories(felt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(felt
  PUBLIC TBB::tbb Threads::Threads
  PRIVATE felt_warnings felt_fp felt_sanitize OpenVDB::openvdb PNG::PNG OpenEXR::OpenEXR PkgConfig::FFTW3F)
target_link_libraries(felt INTERFACE felt_sanitize)
