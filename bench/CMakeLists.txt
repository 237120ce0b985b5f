find_package(benchmark CONFIG REQUIRED)
add_executable(felt_bench bench_main.cpp field_bench.cpp sampler_bench.cpp render_bench.cpp cloud_bench.cpp fluid_bench.cpp advection_bench.cpp particle_bench.cpp sparse_bench.cpp csg_bench.cpp compiled_bench.cpp)
target_link_libraries(felt_bench PRIVATE felt felt_warnings felt_fp benchmark::benchmark OpenVDB::openvdb PkgConfig::FFTW3F ${FFTW3F_THREADS_LIB})
