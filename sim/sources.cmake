add_library(gs_engine STATIC
  sim/checkpoint.cpp
  sim/contact_law.cpp
  sim/deposition.cpp
  sim/force_pass.cpp
  sim/grains.cpp
  sim/integration.cpp
  sim/neighbour_list.cpp
  sim/run_driver.cpp
  sim/simulation.cpp
)
target_include_directories(gs_engine PUBLIC sim)
target_link_libraries(gs_engine PUBLIC gs_lib OpenMP::OpenMP_CXX PRIVATE nlohmann_json::nlohmann_json)
# The force pass gains 4-7 % from the host's vector units and fused multiply-adds
# (docs/performance.md); the binary then runs only on processors like the one that built it.
if(GS_NATIVE)
  target_compile_options(gs_engine PRIVATE -march=native)
endif()
# Square roots that need not set errno (the engine never reads it) vectorise: the force pass
# takes those of a whole block at once (sim/force_pass.cpp).
target_compile_options(gs_engine PRIVATE -fno-math-errno)
# The passes over the grains must give the same bits whether a step's closing and the next
# one's opening run fused or apart (sim/integration.cpp): no contracted multiply-adds there.
set_source_files_properties(sim/integration.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

add_executable(gs_sim sim/main.cpp)
target_link_libraries(gs_sim PRIVATE gs_engine Boost::program_options)
set_target_properties(gs_sim PROPERTIES OUTPUT_NAME gs-sim)
