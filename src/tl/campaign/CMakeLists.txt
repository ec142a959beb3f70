find_package(SQLite3 REQUIRED)
add_library(tl_sqlite sqlite_db.cpp)
target_include_directories(tl_sqlite PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tl_sqlite PUBLIC SQLite::SQLite3)

# Campaigns (issue 10): sweep specs, the SQLite store, threads and MPI.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only (mpi.h), not the deprecated C++ bindings
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(tl_campaign campaign.cpp store.cpp sweep.cpp mpi_sweep.cpp)
target_link_libraries(tl_campaign PUBLIC tl_sim tl_sqlite PRIVATE yaml-cpp nlohmann_json::nlohmann_json MPI::MPI_CXX)
target_compile_definitions(tl_campaign PRIVATE TL_VERSION="${PROJECT_VERSION}")
