add_library(gs_analysis STATIC
  analyze/io_commands.cpp
  analyze/lammps_import.cpp
  analyze/lammps_dump.cpp
  analyze/frame_observables.cpp
  analyze/tessellation.cpp
  analyze/tessellation_exact.cpp
  analyze/statistics.cpp
  analyze/persistence.cpp
  analyze/correlation.cpp
  analyze/analysis_commands.cpp
  analyze/rheology.cpp
  analyze/laws.cpp
  analyze/periodic_components.cpp
  analyze/clusters.cpp
  analyze/profile.cpp
  analyze/structure_commands.cpp
  analyze/network.cpp
  analyze/network_commands.cpp
)
target_include_directories(gs_analysis PUBLIC analyze)
target_link_libraries(gs_analysis PUBLIC gs_lib CGAL::CGAL PkgConfig::FFTW3 OpenMP::OpenMP_CXX ZLIB::ZLIB
                      nlohmann_json::nlohmann_json)

add_executable(gs_analyze analyze/main.cpp)
target_link_libraries(gs_analyze PRIVATE gs_analysis)
set_target_properties(gs_analyze PROPERTIES OUTPUT_NAME gs-analyze)
