# Google Benchmark binaries, one per module: bench_<module>. Run them by hand; they are
# not tests (speed is never asserted in a test).
file(GLOB GAML_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
