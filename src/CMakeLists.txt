# libfelt, one static library per layer (docs/engine.md#layers). A layer links only the layers
# below it, PRIVATE; `felt_layers` (tests/layers.cmake, a ctest) fails if a layer's
# includes or its undefined symbols reach a layer it does not declare, so a dependency
# that points back up is an error, not a habit.

set(FELT_LAYERS "" CACHE INTERNAL "")

# felt_layer(NAME SOURCES ... LAYERS <felt layers below it> LIBS <external targets>)
function(felt_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;LAYERS;LIBS" ${ARGN})
  add_library(felt_${name} STATIC ${L_SOURCES})
  target_include_directories(felt_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
  list(TRANSFORM L_LAYERS PREPEND felt_ OUTPUT_VARIABLE layer_targets)
  target_link_libraries(felt_${name} PRIVATE ${layer_targets} ${L_LIBS} felt_warnings felt_fp felt_sanitize)
  target_link_libraries(felt_${name} INTERFACE felt_sanitize)
  string(REPLACE ";" "," below "${L_LAYERS}")
  set(FELT_LAYERS ${FELT_LAYERS} "${name}:${below}" CACHE INTERNAL "")
endfunction()

felt_layer(util
  SOURCES util/error.cpp util/memory_limit.cpp util/large_stack.cpp util/parallel.cpp util/atomic_file.cpp util/allocation_budget.cpp util/output_path.cpp util/sandbox.cpp util/cancel.cpp
          util/progress.cpp util/input_file.cpp util/isolated.cpp
  LIBS TBB::tbb Threads::Threads)
felt_layer(math
  SOURCES math/domain.cpp math/rotation.cpp
  LAYERS util)
# The compiled backend compiles field/scalar_ops.h into every kernel: a copy in the binary.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/scalar_ops_text.cpp
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/field/scalar_ops.h -DFUNCTION=scalar_ops_source
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/scalar_ops_text.cpp -P ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/field/scalar_ops.h ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMENT "Embedding field/scalar_ops.h for compiled kernels")
felt_layer(field
  SOURCES field/node.cpp field/field.cpp field/derivative.cpp field/ssa.cpp field/lower.cpp field/dead_code.cpp
          field/register_alloc.cpp field/print.cpp field/compile.cpp field/tape.cpp field/eval_batch.cpp
          field/eval_interval.cpp field/prune.cpp field/region_bounds.cpp field/evaluator.cpp field/evaluate.cpp
          field/compiled.cpp ${CMAKE_CURRENT_BINARY_DIR}/scalar_ops_text.cpp
  LAYERS math util
  LIBS TBB::tbb ${CMAKE_DL_LIBS})
felt_layer(grid
  SOURCES grid/grid_data.cpp grid/grid_bounds.cpp grid/sampler.cpp grid/sampler_avx2.cpp grid/brick_plan.cpp grid/cache.cpp grid/cachewrite.cpp grid/grid_leaf.cpp grid/vdb_io.cpp grid/vdb_check.cpp grid/vdb_chunk_guard.cpp
  LAYERS field math util
  LIBS TBB::tbb OpenVDB::openvdb ${BLOSC_LIB})
felt_layer(noise
  SOURCES noise/perlin.cpp noise/perlin_batch.cpp noise/worley.cpp noise/worley_batch.cpp noise/noise_source.cpp noise/noise_fields.cpp noise/fft_noise.cpp
  LAYERS grid field math util
  LIBS PkgConfig::FFTW3F)
felt_layer(fluid
  SOURCES fluid/fftdivfree.cpp
  LAYERS grid field math util
  LIBS TBB::tbb PkgConfig::FFTW3F)
felt_layer(particles
  SOURCES particles/particle_set.cpp particles/particle_field.cpp particles/particle_io.cpp particles/wisps.cpp
  LAYERS geom noise grid field math util
  LIBS TBB::tbb OpenVDB::openvdb)
felt_layer(image
  SOURCES image/png_io.cpp
  LAYERS util
  LIBS PNG::PNG)
felt_layer(render
  SOURCES render/phase.cpp render/camera.cpp render/image.cpp render/ray_box.cpp render/step_sampling.cpp
          render/lights.cpp render/integrator.cpp render/empty_space.cpp render/density_eval.cpp render/majorants.cpp render/environment.cpp render/volpath.cpp render/denoise.cpp render/renderer.cpp
  LAYERS image grid field math util
  LIBS TBB::tbb OpenEXR::OpenEXR)
felt_layer(geom
  SOURCES geom/mesh.cpp geom/mesh_io.cpp geom/levelset_mesh.cpp geom/levelset_domain.cpp geom/knife.cpp geom/closest_point.cpp geom/splat.cpp
  LAYERS grid field math util
  LIBS TBB::tbb OpenVDB::openvdb)

# The standard library written in FELT, compiled into the language layer.
file(GLOB FELT_STDLIB_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/felt/*.felt)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/stdlib_data.cpp
  COMMAND ${CMAKE_COMMAND} -DLIB_DIR=${PROJECT_SOURCE_DIR}/lib/felt -DOUT=${CMAKE_CURRENT_BINARY_DIR}/stdlib_data.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_stdlib.cmake
  DEPENDS ${FELT_STDLIB_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_stdlib.cmake
  COMMENT "Embedding the FELT standard library")
felt_layer(lang
  SOURCES lang/ast.cpp lang/source.cpp lang/lexer.cpp lang/parser.cpp lang/types.cpp lang/value.cpp lang/checker.cpp lang/builtins.cpp
          lang/interpreter.cpp lang/param_value.cpp lang/driver.cpp lang/builtins_render.cpp lang/builtins_shape.cpp lang/builtins_fluid.cpp lang/builtins_particles.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/stdlib_data.cpp
  LAYERS render particles geom fluid noise image grid field math util)

# `felt`: every layer, for the CLI, the tests and the benchmarks.
add_library(felt INTERFACE)
target_link_libraries(felt INTERFACE felt_lang felt_particles felt_geom felt_render felt_fluid felt_noise felt_image felt_grid felt_field
  felt_math felt_util TBB::tbb Threads::Threads felt_sanitize)

# OpenVDB's tree readers (header templates, instantiated here) load bools straight from
# the file's bytes; from a corrupt file those are neither 0 nor 1. That is the
# dependency's deserialisation, not FELT's arithmetic, so UBSan's bool check is off for
# the one file that reads VDB trees (FELT validates what it takes from them).
if(FELT_SANITIZE OR FELT_LIBFUZZER)
  set_source_files_properties(grid/vdb_io.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=bool")
endif()

# The two files that instantiate OpenVDB's readers and writers are a fifth of a sanitizer
# build when instrumented at -O1 (particles/particle_io.cpp alone took 169 s under ASan +
# UBSan; 82 s at -O0). What the sanitizers check there is FELT's handling of files, not
# its speed, so they compile at -O0. (geom/levelset_mesh.cpp, as heavy, stays at -O1: the
# cloud tests build level sets from meshes, and at -O0 they took twice as long.) A file
# with options of its own stays out of unity batches.
if(FELT_SANITIZE OR FELT_TSAN OR FELT_LIBFUZZER)
  set_property(SOURCE grid/vdb_io.cpp particles/particle_io.cpp APPEND PROPERTY COMPILE_OPTIONS -O0)
endif()
# It replaces the global operator new and delete: batched with other files, GCC sees the
# replacement inlined into their allocations and warns of mismatched pairs.
set_property(SOURCE util/allocation_budget.cpp PROPERTY SKIP_UNITY_BUILD_INCLUSION ON)

# libfelt.so: every layer in one shared library for programs outside this tree, installed
# with the public headers and a CMake package: `cmake --install build --prefix P`, then
# find_package(felt) gives felt::felt (docs/engine.md#c-quick-start). TBB, OpenVDB and the
# other dependencies stay behind it: felt/felt.h includes none of their headers
# (tests/install checks), and the library names them as its own needed libraries.
if(FELT_BUILD_LIBRARY)
  include(GNUInstallDirs)
  set(layer_objects "")
  foreach(entry IN LISTS FELT_LAYERS)
    string(REGEX REPLACE ":.*" "" layer "${entry}")
    list(APPEND layer_objects $<TARGET_OBJECTS:felt_${layer}>)
  endforeach()
  add_library(felt_library SHARED ${layer_objects})
  add_library(felt::felt ALIAS felt_library)
  set_target_properties(felt_library PROPERTIES OUTPUT_NAME felt EXPORT_NAME felt
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_link_libraries(felt_library PRIVATE felt_warnings TBB::tbb Threads::Threads OpenVDB::openvdb ${BLOSC_LIB}
    OpenEXR::OpenEXR PNG::PNG PkgConfig::FFTW3F)
  target_include_directories(felt_library
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/felt>)
  target_compile_features(felt_library INTERFACE cxx_std_20)
  install(TARGETS felt_library EXPORT felt-targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  # The layers' headers under include/felt/, as the sources name them ("field/field.h");
  # those that include a dependency's headers are the implementation's, not installed.
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/felt
    FILES_MATCHING PATTERN "*.h" PATTERN "*.def"
    REGEX "/(util/parallel|render/lights|grid/vdb_file|grid/vdb_transform|grid/vdb_bricks)\\.h$" EXCLUDE)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/felt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT felt-targets NAMESPACE felt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/felt)
  include(CMakePackageConfigHelpers)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/felt-config-version.cmake COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_SOURCE_DIR}/cmake/felt-config.cmake ${PROJECT_BINARY_DIR}/felt-config-version.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/felt)
endif()
