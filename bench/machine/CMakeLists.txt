# Machine facts for reading the thread figures: each CPU alone, and a cache
# line's round trip between two CPUs (Linux: pins threads to CPUs).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  find_package(Threads REQUIRED)
  slsdem_add_bench(bench_machine SOURCES bench_machine.c LIBRARIES Threads::Threads)
endif()
