# Campaigns (issue 10). tl_sqlite: the RAII layer over SQLite; tl_campaign: sweep specs,
# the store, threads and MPI; tl_stats: `tetherland stats` (reads a campaign database:
# pass rates, percentiles, the envelope plot with PLplot).
find_package(SQLite3 REQUIRED)
# PkgConfig::PLPLOTCXX of src/tl/analysis is visible in that folder only (an imported
# target is directory-scoped): made again here.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOTCXX REQUIRED IMPORTED_TARGET plplot-c++)
add_library(tl_sqlite sqlite_db.cpp)
target_include_directories(tl_sqlite PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tl_sqlite PUBLIC SQLite::SQLite3)
add_library(tl_stats stats.cpp stats_plot.cpp)
target_link_libraries(tl_stats PUBLIC tl_sqlite PRIVATE PkgConfig::PLPLOTCXX nlohmann_json::nlohmann_json)

set(MPI_CXX_SKIP_MPICXX ON)  # the C API only (mpi.h), not the deprecated C++ bindings
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(tl_campaign campaign.cpp store.cpp sweep.cpp mpi_sweep.cpp)
target_link_libraries(tl_campaign PUBLIC tl_sim tl_sqlite PRIVATE yaml-cpp nlohmann_json::nlohmann_json MPI::MPI_CXX)
target_compile_definitions(tl_campaign PRIVATE TL_VERSION="${PROJECT_VERSION}")
