# Latency recorder, histograms, the Chrome-trace writer, thread CPU clocks, the machine's load
# (/proc/stat: steal, other processes) (DESIGN §6) and the profile report (profiling/report/:
# profile.json, profile.md, PNG plots). Its own library, built whether or not the benchmarks
# are, because the runtime (semex_pipeline) records through it. It depends on semex_core only
# (frames, atomic files, plots), never on pipeline/.
add_library(semex_profiling latency_histogram.cpp stage_recorder.cpp chrome_trace.cpp
                            thread_cpu.cpp machine_load.cpp
                            ${PROJECT_SOURCE_DIR}/profiling/report/profile_report.cpp)
target_include_directories(semex_profiling PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/semex>)
target_compile_options(semex_profiling PRIVATE ${SEMEX_WARNINGS})
target_link_libraries(semex_profiling PUBLIC semex_core nlohmann_json::nlohmann_json)
