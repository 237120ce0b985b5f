# Test programs compile at -O1 in every build: their own code is set-up and checks; what
# they test is the libraries, compiled as the preset says. -O3 on gtest's expansions only
# lengthened the build (a third of it was the tests).
add_compile_options(-O1)

find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Where the test programs find the checkout: one object file (tests/support/test_paths.h).
add_library(felt_test_paths OBJECT support/test_paths.cpp)
target_compile_definitions(felt_test_paths PRIVATE FELT_PATH_SOURCE="${PROJECT_SOURCE_DIR}"
  FELT_PATH_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp" FELT_PATH_BINARY="$<TARGET_FILE:felt_cli>")
target_include_directories(felt_test_paths PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)

# The unit tests, in three programs by what they exercise (docs/testing.md):
#   felt_unit_tests      label unit
#   felt_parallel_tests  label parallel: code on all cores, run again under TSan
#   felt_study_tests     the studies: label study at FELT_TEST_SIZE=full (scripts/studies.sh),
#                        and their reduced forms, label unit, at FELT_TEST_SIZE=small
# Every tests/unit/*_test.cpp belongs to exactly one (checked below), so a new file of
# parallel tests cannot be left out of the TSan run by accident.
set(unit_test_sources
  unit/math_test.cpp unit/field_build_test.cpp unit/derivative_test.cpp unit/conformance_test.cpp
  unit/vdb_test.cpp unit/noise_test.cpp unit/gridless_test.cpp unit/api_example_test.cpp
  unit/notes_scripts_test.cpp unit/knife_test.cpp unit/closest_point_test.cpp unit/render_golden_test.cpp
  unit/geom_test.cpp unit/fft_noise_test.cpp unit/cloud_figures_test.cpp unit/sdf_gradient_test.cpp
  unit/builtin_args_test.cpp unit/files_test.cpp unit/script_limits_test.cpp unit/memory_limit_test.cpp
  unit/vdb_corrupt_test.cpp unit/particles_test.cpp unit/prune_test.cpp unit/compiled_test.cpp unit/environment_test.cpp)
set(parallel_test_sources
  unit/parallel_test.cpp unit/evaluator_test.cpp unit/cache_test.cpp unit/sparse_cache_test.cpp
  unit/fftdivfree_test.cpp unit/render_test.cpp unit/particles_parallel_test.cpp unit/region_bounds_test.cpp
  unit/volpath_test.cpp unit/denoise_test.cpp)
set(study_test_sources unit/advection_study_test.cpp)
file(GLOB all_unit_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
foreach(source IN LISTS all_unit_tests)
  set(places 0)
  foreach(list IN ITEMS unit_test_sources parallel_test_sources study_test_sources)
    if(source IN_LIST ${list})
      math(EXPR places "${places} + 1")
    endif()
  endforeach()
  if(NOT places EQUAL 1)
    message(FATAL_ERROR "tests/${source} must be in exactly one of the lists of unit tests in tests/CMakeLists.txt")
  endif()
endforeach()

function(felt_unit_program name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE felt felt_test_paths felt_warnings felt_fp GTest::gtest_main
    OpenEXR::OpenEXR OpenVDB::openvdb)
endfunction()
felt_unit_program(felt_unit_tests ${unit_test_sources})
# The long poles (tens of seconds each, minutes under the sanitizers) start first: with
# the rest of the suite beside them they no longer decide when it ends. Every test is
# registered once, by one of the two calls.
set(long_unit_tests "CloudFigures.*:FieldBuild.VeryDeepGraphsCompileWithoutOverflowingTheStack")
gtest_discover_tests(felt_unit_tests DISCOVERY_TIMEOUT 120 TEST_FILTER "-${long_unit_tests}" PROPERTIES LABELS unit)
gtest_discover_tests(felt_unit_tests DISCOVERY_TIMEOUT 120 TEST_FILTER "${long_unit_tests}" PROPERTIES LABELS unit COST 30)
felt_unit_program(felt_parallel_tests ${parallel_test_sources})
gtest_discover_tests(felt_parallel_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS parallel)
felt_unit_program(felt_study_tests ${study_test_sources})
gtest_discover_tests(felt_study_tests DISCOVERY_TIMEOUT 120 TEST_PREFIX "study."
  PROPERTIES LABELS study ENVIRONMENT FELT_TEST_SIZE=full TIMEOUT 3600)
gtest_discover_tests(felt_study_tests DISCOVERY_TIMEOUT 120 TEST_PREFIX "reduced."
  PROPERTIES LABELS unit ENVIRONMENT FELT_TEST_SIZE=small COST 10)

# The CLI's default job must run and write its image.
add_test(NAME cli.default_job
  COMMAND ${CMAKE_COMMAND} -DFELT=$<TARGET_FILE:felt_cli> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tmp/cli-demo.png
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/default_job.cmake)
add_test(NAME cli.phaseplot
  COMMAND ${CMAKE_COMMAND} -DFELT=$<TARGET_FILE:felt_cli> -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/phaseplot.cmake)
add_test(NAME cli.bad_option COMMAND felt_cli --width -3)
set_tests_properties(cli.bad_option PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.version COMMAND felt_cli --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^felt [0-9]+\\.[0-9]+\\.[0-9]+")

# Golden language tests and the error corpus: one test per script.
add_executable(felt_golden_tests lang/golden_test.cpp)
target_link_libraries(felt_golden_tests PRIVATE felt_test_paths felt_warnings GTest::gtest_main)
add_dependencies(felt_golden_tests felt_cli)
gtest_discover_tests(felt_golden_tests DISCOVERY_TIMEOUT 120 DISCOVERY_MODE PRE_TEST PROPERTIES LABELS lang)

# The fuzzer: bounded in time, run under the sanitizers in CI like every test.
add_executable(felt_fuzz_tests fuzz/fuzz_test.cpp)
target_link_libraries(felt_fuzz_tests PRIVATE felt felt_test_paths felt_warnings GTest::gtest_main)
add_test(NAME fuzz.language COMMAND felt_fuzz_tests)
set_tests_properties(fuzz.language PROPERTIES LABELS fuzz TIMEOUT 600 COST 20)

# The random-graph differential fuzzer: folding, interval bounds and exact gradients
# checked against the batch evaluator on 10^4 seeded expressions (2 x 10^3 at
# FELT_TEST_SIZE=small, the sanitizer runs).
add_executable(felt_graph_fuzz fuzz/graph_fuzz_main.cpp fuzz/random_graph.cpp)
target_link_libraries(felt_graph_fuzz PRIVATE felt felt_warnings felt_fp)
add_test(NAME fuzz.graphs COMMAND felt_graph_fuzz)
# The compiled backend against the interpreter, kernels of 250 random expressions each,
# compiled into a cache in the build tree.
add_test(NAME fuzz.graphs_compiled COMMAND felt_graph_fuzz --compiled 1000)
set_tests_properties(fuzz.graphs_compiled PROPERTIES LABELS fuzz TIMEOUT 900 COST 20
  ENVIRONMENT FELT_KERNEL_CACHE=${CMAKE_CURRENT_BINARY_DIR}/tmp/kernels)
set_tests_properties(fuzz.graphs PROPERTIES LABELS fuzz TIMEOUT 900 COST 20)

# Coverage-guided fuzz targets (tests/fuzz/libfuzzer). With FELT_LIBFUZZER (the `fuzz`
# preset, clang) they are libFuzzer binaries; otherwise a replay driver runs them once
# over their corpus: the seeds, the cases that once failed, and the script suites.
set(fuzz_corpora
  "script|${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/script ${CMAKE_CURRENT_SOURCE_DIR}/lang ${CMAKE_CURRENT_SOURCE_DIR}/errors"
  "obj|${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/obj"
  "ply|${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/ply"
  "vdb|${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/vdb")
add_library(felt_fuzz_support STATIC fuzz/libfuzzer/fuzz_support.cpp)
target_link_libraries(felt_fuzz_support PUBLIC felt felt_warnings)
foreach(entry IN LISTS fuzz_corpora)
  string(REGEX REPLACE "\\|.*" "" target "${entry}")
  string(REGEX REPLACE "^[^|]*\\|" "" dirs "${entry}")
  separate_arguments(dirs)
  set(source fuzz/libfuzzer/fuzz_${target}.cpp)
  if(target STREQUAL "obj" OR target STREQUAL "ply")
    set(source fuzz/libfuzzer/fuzz_mesh.cpp)
  endif()
  if(FELT_LIBFUZZER)
    add_executable(felt_fuzz_${target} ${source})
    target_link_options(felt_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz.corpus.${target} COMMAND felt_fuzz_${target} -runs=0 ${dirs})
  else()
    add_executable(felt_fuzz_${target} ${source} fuzz/libfuzzer/replay_main.cpp)
    add_test(NAME fuzz.corpus.${target} COMMAND felt_fuzz_${target} ${dirs})
  endif()
  target_link_libraries(felt_fuzz_${target} PRIVATE felt_fuzz_support)
  target_compile_definitions(felt_fuzz_${target} PRIVATE FELT_FUZZ_EXTENSION=".${target}")
  set_tests_properties(fuzz.corpus.${target} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()

# The CLI's subcommands and exit statuses.
add_test(NAME cli.help COMMAND felt_cli help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "cacheread +the field interpolating a cache")
add_test(NAME cli.help_one COMMAND felt_cli help grad)
set_tests_properties(cli.help_one PROPERTIES PASS_REGULAR_EXPRESSION "matrixfield grad\\(vectorfield f\\)")
add_test(NAME cli.help_library COMMAND felt_cli help nacelle)
set_tests_properties(cli.help_library PROPERTIES PASS_REGULAR_EXPRESSION "vectorfield nacelle\\(scalarfield Lo, scalarfield Lr, int iterations\\) +\\(lib/felt/nacelle.felt\\)")
add_test(NAME cli.help_unknown COMMAND felt_cli help no_such_builtin)
set_tests_properties(cli.help_unknown PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.check_ok COMMAND felt_cli check ${CMAKE_CURRENT_SOURCE_DIR}/notes/nacelle.felt)
add_test(NAME cli.check_error COMMAND felt_cli check ${CMAKE_CURRENT_SOURCE_DIR}/errors/type_no_cascade.felt)
set_tests_properties(cli.check_error PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.missing_script COMMAND felt_cli run ${CMAKE_CURRENT_SOURCE_DIR}/no_such_script.felt)
set_tests_properties(cli.missing_script PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.bad_set_syntax COMMAND felt_cli run ${CMAKE_CURRENT_SOURCE_DIR}/lang/params.felt --set novalue)
set_tests_properties(cli.bad_set_syntax PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.readme_tour
  COMMAND ${CMAKE_COMMAND} -DFELT=$<TARGET_FILE:felt_cli> -DREADME=${PROJECT_SOURCE_DIR}/README.md
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tmp/readme_tour.felt -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/readme_tour.cmake)
add_test(NAME cli.demo_slice COMMAND felt_cli demo --width 32 --height 24 -o ${CMAKE_CURRENT_BINARY_DIR}/tmp/demo-slice.png)
# Every example runs at a small size.
add_test(NAME examples.bunny_cloud
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/bunny_cloud.felt --set width=32 --set height=24 --set cell=0.4 --set shadowres=16
          --set meshout=${CMAKE_CURRENT_BINARY_DIR}/tmp/bunny_cloud.ply -o ${CMAKE_CURRENT_BINARY_DIR}/tmp/bunny_cloud.png
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Perlin layers: the reach of their displacement is bounded over all space (it was NaN).
add_test(NAME examples.bunny_cloud_perlin
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/bunny_cloud.felt --set noise=perlin --set width=32 --set height=24
          --set cell=0.4 --set basecell=0.4 --set shadowres=16 -o ${CMAKE_CURRENT_BINARY_DIR}/tmp/bunny_cloud_perlin.png
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(examples.bunny_cloud examples.bunny_cloud_perlin PROPERTIES LABELS examples)
add_test(NAME examples.csg_union
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/csg_union.felt --set width=32 --set height=24 --set shapes=40
          -o ${CMAKE_CURRENT_BINARY_DIR}/tmp/csg_union.png)
set_tests_properties(examples.csg_union PROPERTIES LABELS examples)
add_test(NAME examples.hotcold
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/hotcold.felt --frames 1-2 --set cellsize=0.5 --set size=24 --set renderevery=2
          --set save=false --set gridless=true --set name=${CMAKE_CURRENT_BINARY_DIR}/tmp/hotcold_example)
add_test(NAME examples.slab
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/slab.felt --frames 1-11 --set cellsize=0.25 --set size=30
          --set name=${CMAKE_CURRENT_BINARY_DIR}/tmp/slab_example)
set_tests_properties(examples.hotcold examples.slab PROPERTIES LABELS examples)
# Chapters 7-8: the wall of spheres' velocity frames first, then each kind of advection.
set(EXAMPLE_TMP ${CMAKE_CURRENT_BINARY_DIR}/tmp)
add_test(NAME examples.wall_simulate
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/wall.felt --set mode=simulate --set velocity=${EXAMPLE_TMP}/wall_vel)
add_test(NAME examples.wall
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/wall.felt --set frames=6 --set gridded=3 --set size=24
          --set velocity=${EXAMPLE_TMP}/wall_vel --set name=${EXAMPLE_TMP}/wall_gridless)
add_test(NAME examples.wall_selma
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/wall.felt --set frames=6 --set method=selma2 --set size=24
          --set velocity=${EXAMPLE_TMP}/wall_vel --set name=${EXAMPLE_TMP}/wall_selma)
set_tests_properties(examples.wall_simulate PROPERTIES FIXTURES_SETUP wall_velocity)
set_tests_properties(examples.wall examples.wall_selma PROPERTIES FIXTURES_REQUIRED wall_velocity)
add_test(NAME examples.gridless_step
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/gridless_step.felt --set size=24 --set cell=0.1 --set shadowres=24
          --set name=${EXAMPLE_TMP}/gridless_step)
add_test(NAME examples.wake
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/wake.felt --set frames=3 --set cell=0.8 --set name=${EXAMPLE_TMP}/wake)
add_test(NAME examples.bunny_wake
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/bunny_cloud.felt --set width=32 --set height=24 --set cell=0.4
          --set shadowres=16 --set wake=${EXAMPLE_TMP}/wake --set wakeframes=3 --set wakecell=0.8
          -o ${EXAMPLE_TMP}/bunny_wake.png
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(examples.wake PROPERTIES FIXTURES_SETUP wake_velocity)
set_tests_properties(examples.bunny_wake PROPERTIES FIXTURES_REQUIRED wake_velocity)
add_test(NAME examples.knife
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/knife.felt --set cell=0.1 --set size=24 --set name=${EXAMPLE_TMP}/knife)
add_test(NAME examples.nacelle
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/nacelle.felt --set cell=0.1 --set size=24 --set name=${EXAMPLE_TMP}/nacelle)
set_tests_properties(examples.nacelle PROPERTIES LABELS examples PASS_REGULAR_EXPRESSION "largest \\|Lr\\(X\\) - Lo\\| [0-9.]+e-0[5-9]")
set_tests_properties(examples.knife PROPERTIES PASS_REGULAR_EXPRESSION "5 blades: [0-9]+ of 32 sign patterns kept, [0-9]+ connected pieces")
add_test(NAME examples.wisp_cover
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/wisp_cover.felt --set numchildren=200000 --set cells=32 --set width=32
          --set height=32 --set points=${EXAMPLE_TMP}/wisp_children.vdb -o ${EXAMPLE_TMP}/wisp_cover.png)
set_tests_properties(examples.wisp_cover PROPERTIES PASS_REGULAR_EXPRESSION "wisps: 200000 children in")
add_test(NAME examples.wisp_ride
  COMMAND felt_cli run ${PROJECT_SOURCE_DIR}/examples/wisp_ride.felt --frames 1-2 --set numchildren=20000 --set cell=0.2
          --set width=32 --set height=24 -o ${EXAMPLE_TMP}/ride.%04d.png)
set_tests_properties(examples.gridless_step PROPERTIES COST 20)
set_tests_properties(examples.wall_simulate examples.wall examples.wall_selma examples.gridless_step examples.wake
                     examples.bunny_wake examples.knife examples.wisp_cover examples.wisp_ride PROPERTIES LABELS examples)
add_test(NAME cli.bad_args
  COMMAND ${CMAKE_COMMAND} -DFELT=$<TARGET_FILE:felt_cli> -DSCRIPT=${PROJECT_SOURCE_DIR}/examples/pyroclastic_sphere.felt
          -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_args.cmake)
# AddressSanitizer reserves terabytes of shadow address space, so a process under an
# address-space rlimit cannot start in that build; the release build runs this test.
if(NOT FELT_SANITIZE)
  add_test(NAME cli.rlimit
    COMMAND ${CMAKE_COMMAND} -DFELT=$<TARGET_FILE:felt_cli> -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/rlimit.cmake)
endif()
add_test(NAME cli.sandbox
  COMMAND ${CMAKE_COMMAND} -DFELT=$<TARGET_FILE:felt_cli> -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/sandbox.cmake)
set_tests_properties(cli.sandbox PROPERTIES TIMEOUT 120)
add_test(NAME cli.wedge
  COMMAND ${CMAKE_COMMAND} -DFELT=$<TARGET_FILE:felt_cli> -DSCRIPT=${PROJECT_SOURCE_DIR}/examples/pyroclastic_sphere.felt
          -DFILES_SCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/cli/wedge_files.felt
          -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/wedge.cmake)

add_test(NAME cli.strips
  COMMAND ${CMAKE_COMMAND} -DFELT=$<TARGET_FILE:felt_cli> -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/cli/strips_scene.felt
          -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/strips.cmake)

add_test(NAME cli.farm_dry_run
  COMMAND ${CMAKE_COMMAND} -DFELT=$<TARGET_FILE:felt_cli> -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/cli/strips_scene.felt
          -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/farm_dry_run.cmake)
# felt farm end to end on a Slurm cluster the test starts on this machine (skipped, with
# the reason, where Slurm cannot start).
add_test(NAME cli.farm_slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/farm_slurm.sh $<TARGET_FILE:felt_cli> ${CMAKE_CURRENT_BINARY_DIR}/tmp/farm
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/strips_scene.felt)
set_tests_properties(cli.farm_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)

add_test(NAME cli.frames
  COMMAND ${CMAKE_COMMAND} -DFELT=$<TARGET_FILE:felt_cli> -DSCRIPT=${PROJECT_SOURCE_DIR}/examples/hotcold.felt
          -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/frames.cmake)

# The layers of src/ depend only downward (docs/engine.md#layers).
set(layer_archives "")
foreach(entry IN LISTS FELT_LAYERS)
  string(REGEX REPLACE ":.*" "" layer "${entry}")
  list(APPEND layer_archives $<TARGET_FILE:felt_${layer}>)
endforeach()
string(REPLACE ";" "|" layer_list "${FELT_LAYERS}")
string(REPLACE ";" "|" layer_archive_list "${layer_archives}")
add_test(NAME build.layers
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/src -DNM=${CMAKE_NM} "-DLAYERS=${layer_list}"
          "-DARCHIVES=${layer_archive_list}" -P ${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake)
set_tests_properties(build.layers PROPERTIES LABELS build)

# The Python module (python/): pytest, one test per file, each in its own scratch
# directory (tests/python/conftest.py); nothing is written into the checkout.
if(FELT_BUILD_PYTHON)
  set(felt_python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;FELT_SOURCE_DIR=${PROJECT_SOURCE_DIR};FELT_BINARY=$<TARGET_FILE:felt_cli>")
  if(FELT_PYTHON_PRELOAD)  # the sanitizers' runtimes (python/CMakeLists.txt)
    string(APPEND felt_python_env ";LD_PRELOAD=${FELT_PYTHON_PRELOAD};ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0")
  endif()
  file(GLOB felt_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file IN LISTS felt_python_tests)
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python.${test_name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp/pytest-${test_name} ${test_file})
    set_tests_properties(python.${test_name} PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT "${felt_python_env}")
  endforeach()
endif()

# FELT installed as a library and used by a project of its own (docs/engine.md's C++
# quick start): the install, the public header's includes, find_package(felt), a run.
if(FELT_BUILD_LIBRARY)
  add_test(NAME build.install_consumer
    COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp/install_consumer
            -DDOC=${PROJECT_SOURCE_DIR}/docs/engine.md -DCXX=${CMAKE_CXX_COMPILER} "-DGENERATOR=${CMAKE_GENERATOR}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_consumer.cmake)
  set_tests_properties(build.install_consumer PROPERTIES LABELS build TIMEOUT 300)
endif()
