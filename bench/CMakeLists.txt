# Google Benchmark programs (results are written down in docs/performance.md).
find_package(benchmark REQUIRED)

# seqsync_bench(NAME SOURCE LIBS...)
function(seqsync_bench name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark seqsync_warnings)
endfunction()

seqsync_bench(executor_bench executor_bench.cpp seqsync::execute seqsync::teach)
seqsync_bench(learn_bench learn_bench.cpp seqsync::learn seqsync::teach)
seqsync_bench(segment_bench segment_bench.cpp seqsync::segment seqsync::teach)
seqsync_bench(sync_bench sync_bench.cpp seqsync::sync seqsync::teach)
seqsync_bench(csv_bench csv_bench.cpp seqsync::data seqsync::teach)

# The simulation stage (MuJoCo): simulated seconds per wall second (docs/simulation.md).
if(TARGET seqsync_sim)
  seqsync_bench(sim_bench sim_bench.cpp seqsync::sim)
endif()
