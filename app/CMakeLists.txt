add_library(cubefsi_app_lib CommandLine.cpp Progress.cpp Decomposition.cpp MemoryEstimate.cpp NumericalFailure.cpp RestartCase.cpp RunChecks.cpp RunControl.cpp StepOutputs.cpp)
cubefsi_include_root(cubefsi_app_lib app)
target_link_libraries(cubefsi_app_lib PUBLIC cubefsi_io cubefsi_core)

add_executable(cubefsi main.cpp)
target_link_libraries(cubefsi PRIVATE cubefsi_app_lib)

# Benchmark B4 (scripts/bench/run_bench.py): the Poisson solve alone.
add_executable(cubefsi-poisson-bench PoissonBench.cpp)
target_link_libraries(cubefsi-poisson-bench PRIVATE cubefsi_core)
