find_package(GTest REQUIRED)
include(GoogleTest)

function(gs_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${GS_TEST_LIBS})
  # Passive OpenMP waits: ctest -j2 runs two multi-threaded tests on two cores, and spinning
  # threads would then starve each other. A unit test takes seconds; one that deadlocks (a
  # thread left at a barrier) fails after five minutes instead of holding the suite.
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} TIMEOUT 300 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60)
endfunction()

set(GS_TEST_LIBS gs_lib)
gs_test(test_box unit test_box.cpp)
gs_test(test_stream unit test_stream.cpp)
target_compile_definitions(test_stream PRIVATE GS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gs_test(test_archive unit test_archive.cpp)
target_compile_definitions(test_archive PRIVATE GS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(GS_TEST_LIBS gs_engine)
gs_test(test_sim unit test_sim.cpp)
target_compile_definitions(test_sim PRIVATE GS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_test(NAME cli.contract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh
         $<TARGET_FILE:gs_sim> $<TARGET_FILE:gs_analyze>)
# Under the sanitizers (tests/sanitize.sh) everything runs several times slower.
if(GS_SANITIZE)
  set(GS_CLI_TIMEOUT 2400)
else()
  set(GS_CLI_TIMEOUT 600)
endif()
set_tests_properties(cli.contract PROPERTIES LABELS integration TIMEOUT ${GS_CLI_TIMEOUT}
                     ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

set(GS_TEST_LIBS gs_commands)
gs_test(test_tessellation unit test_tessellation.cpp)
gs_test(test_analysis unit test_analysis.cpp)
gs_test(test_structure unit test_structure.cpp)
gs_test(test_laws unit test_laws.cpp)
gs_test(test_pipeline unit test_pipeline.cpp)
gs_test(test_motion unit test_motion.cpp)
gs_test(test_fields unit test_fields.cpp)

# The fuzz targets (tests/fuzz/; tests/fuzz/run_fuzz.sh builds them with libFuzzer and fuzzes):
# here each runs over its committed corpus, as a unit test, without a fuzzing compiler.
foreach(target stream archive checkpoint dump resume)
  set(library gs_engine)
  if(target STREQUAL dump)
    set(library gs_formats)  # the LAMMPS import
  endif()
  add_executable(fuzz_${target}_corpus fuzz/fuzz_${target}.cpp fuzz/corpus_main.cpp)
  target_link_libraries(fuzz_${target}_corpus PRIVATE ${library})
  set(fixture GS_FUZZ_RESUME_CHECKPOINT="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/resume/run.gs.checkpoint"
      GS_FUZZ_RESUME_JOURNAL="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/resume/killed.gs")
  target_compile_definitions(fuzz_${target}_corpus PRIVATE ${fixture})
  add_test(NAME fuzz.${target}_corpus COMMAND fuzz_${target}_corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target})
  set_tests_properties(fuzz.${target}_corpus PROPERTIES LABELS unit TIMEOUT 300)
  if(GS_FUZZ)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE ${library})
    target_compile_definitions(fuzz_${target} PRIVATE ${fixture})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

# Benchmarks print their figures; they are not tests (docs/performance.md).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_analysis bench/bench_analysis.cpp)
  target_link_libraries(bench_analysis PRIVATE gs_commands gs_engine benchmark::benchmark)
endif()
add_executable(bench_io bench/bench_io.cpp)
target_link_libraries(bench_io PRIVATE gs_commands)
add_executable(bench_network bench/bench_network.cpp)
target_link_libraries(bench_network PRIVATE gs_commands)
add_executable(restitution_scan bench/restitution_scan.cpp)
target_link_libraries(restitution_scan PRIVATE gs_engine)
add_executable(pressure_loop bench/pressure_loop.cpp)
target_link_libraries(pressure_loop PRIVATE gs_engine gs_commands)
find_package(Threads REQUIRED)
add_executable(core_latency bench/core_latency.cpp)
target_link_libraries(core_latency PRIVATE gs_warnings Threads::Threads)

add_test(NAME pressure.variants COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pressure_control_test.sh
         $<TARGET_FILE:gs_sim> $<TARGET_FILE:gs_analyze>)
set_tests_properties(pressure.variants PROPERTIES LABELS integration TIMEOUT 900
                     ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
add_test(NAME validate.pressure_control COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_pressure.sh
         $<TARGET_FILE:gs_sim> $<TARGET_FILE:gs_analyze>)
set_tests_properties(validate.pressure_control PROPERTIES LABELS validate TIMEOUT 1800)

add_test(NAME validate.cohesive_transition COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_transition.sh
         $<TARGET_FILE:gs_sim> $<TARGET_FILE:gs_analyze>)
set_tests_properties(validate.cohesive_transition PROPERTIES LABELS validate TIMEOUT 600
                     ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

add_test(NAME integration.campaign COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(integration.campaign PROPERTIES LABELS integration TIMEOUT 900
                     ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# The accuracy charts and tables are regenerated from the committed data/accuracy alone.
add_test(NAME integration.accuracy_charts
         COMMAND bash -c "out=$(mktemp -d) && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/granshear accuracy ${PROJECT_SOURCE_DIR}/data/accuracy $out > $out/tables.md && for c in timestep size stiffness pressure correlation persistence; do test -s $out/accuracy_$c.png && test -s $out/accuracy_$c.pdf || exit 1; done && grep -q '| 16000 |' $out/tables.md && rm -rf $out")
set_tests_properties(integration.accuracy_charts PROPERTIES LABELS integration TIMEOUT 120)

set(GS_TEST_LIBS gs_commands gs_engine)
gs_test(test_import unit test_import.cpp)
gs_test(test_network unit test_network.cpp)

# Exports read back by LAMMPS and ASE, a LAMMPS-written dump imported (skipped without them).
add_test(NAME integration.exchange COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exchange_test.sh
         $<TARGET_FILE:gs_sim> $<TARGET_FILE:gs_analyze>)
set_tests_properties(integration.exchange PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)
add_test(NAME validate.seeds COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_seeds.sh $<TARGET_FILE:gs_sim> $<TARGET_FILE:gs_analyze>)
set_tests_properties(validate.seeds PROPERTIES LABELS validate TIMEOUT 2400)
add_test(NAME validate.two_engines COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_engines.sh ${PROJECT_BINARY_DIR})
set_tests_properties(validate.two_engines PROPERTIES LABELS validate TIMEOUT 1800 SKIP_RETURN_CODE 77)
# The campaign through a real single-node Slurm, one job cancelled (skipped without slurm-wlm).
add_test(NAME validate.slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(validate.slurm PROPERTIES LABELS validate TIMEOUT 900 SKIP_RETURN_CODE 77)

# analyze/'s rooms and the length of its functions (README, "Layout").
add_test(NAME layout.rooms COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layout.rooms PROPERTIES LABELS unit TIMEOUT 60)

# The Python module against the commands' JSON (python/tests, pytest from Debian).
if(GS_PYTHON)
  add_test(NAME python.api COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python.api PROPERTIES LABELS integration TIMEOUT 300
                       ENVIRONMENT "GS_BUILD=${PROJECT_BINARY_DIR};GRANSHEAR_BUILD=${PROJECT_BINARY_DIR};PYTHONPATH=${PROJECT_SOURCE_DIR}/python;OMP_WAIT_POLICY=PASSIVE")
endif()

# gs-analyze all: its reports the bytes of the commands' (one read per run).
add_test(NAME integration.all COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/all_test.sh $<TARGET_FILE:gs_sim> $<TARGET_FILE:gs_analyze>)
set_tests_properties(integration.all PROPERTIES LABELS integration TIMEOUT 300 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
# gs-analyze motion and fields: the MSD against LAMMPS compute msd, reconstruction, maps read by h5py, refusals.
add_test(NAME integration.motion COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/motion_test.sh $<TARGET_FILE:gs_sim> $<TARGET_FILE:gs_analyze>)
set_tests_properties(integration.motion PROPERTIES LABELS integration TIMEOUT 300 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
