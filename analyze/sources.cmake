# analyze/ in three rooms (README, "Layout"): the analyses compute and return (no Boost, no
# stdout or stderr, nothing of the command line: what the Python module calls); the formats read
# and write other programs' files; the commands parse, call and print.
add_library(gs_analyses STATIC
  analyze/analyses/statistics.cpp
  analyze/analyses/frame_observables.cpp
  analyze/analyses/tessellation.cpp
  analyze/analyses/tessellation_exact.cpp
  analyze/analyses/persistence.cpp
  analyze/analyses/correlation.cpp
  analyze/analyses/rheology.cpp
  analyze/analyses/laws.cpp
  analyze/analyses/periodic_components.cpp
  analyze/analyses/clusters.cpp
  analyze/analyses/profile.cpp
  analyze/analyses/network.cpp
  analyze/analyses/motion.cpp
  analyze/analyses/fields.cpp
)
target_include_directories(gs_analyses PUBLIC analyze/analyses)
target_link_libraries(gs_analyses PUBLIC gs_lib CGAL::CGAL PkgConfig::FFTW3 OpenMP::OpenMP_CXX)

add_library(gs_formats STATIC
  analyze/formats/lammps_dump.cpp
  analyze/formats/lammps_import.cpp
  analyze/formats/xyz.cpp
)
target_include_directories(gs_formats PUBLIC analyze/formats)
target_link_libraries(gs_formats PUBLIC gs_analyses ZLIB::ZLIB)

add_library(gs_commands STATIC
  analyze/commands/run_input.cpp
  analyze/commands/rheology_report.cpp
  analyze/commands/reports.cpp
  analyze/commands/io_commands.cpp
  analyze/commands/analysis_commands.cpp
  analyze/commands/structure_commands.cpp
  analyze/commands/network_commands.cpp
  analyze/commands/motion_commands.cpp
  analyze/commands/fields_commands.cpp
  analyze/commands/all_commands.cpp
)
target_include_directories(gs_commands PUBLIC analyze/commands)
target_link_libraries(gs_commands PUBLIC gs_analyses gs_formats Boost::program_options nlohmann_json::nlohmann_json)

add_executable(gs_analyze analyze/commands/main.cpp)
target_link_libraries(gs_analyze PRIVATE gs_commands)
set_target_properties(gs_analyze PROPERTIES OUTPUT_NAME gs-analyze)
