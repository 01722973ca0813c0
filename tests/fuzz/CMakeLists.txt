# Fuzz harnesses (harnesses.h). Every build replays them over the shipped files
# and regressions/ (ctest fuzz_regressions); QUADSIM_FUZZ=ON (clang) also links
# each as a libFuzzer executable, fuzz_<harness>, run by tests/fuzz/run.sh.
add_library(quadsim_fuzz_harnesses STATIC harnesses.cc)
target_link_libraries(quadsim_fuzz_harnesses PUBLIC quadsim_app)

quadsim_add_test(fuzz_regressions regressions_test.cc dict_test.cc)
target_link_libraries(fuzz_regressions PRIVATE quadsim_fuzz_harnesses)

if(QUADSIM_FUZZ)
  foreach(harness scenario robot gait criterion)
    add_executable(fuzz_${harness} fuzz_main.cc)
    target_compile_definitions(fuzz_${harness} PRIVATE QUADSIM_FUZZ_HARNESS=${harness})
    target_link_libraries(fuzz_${harness} PRIVATE quadsim_fuzz_harnesses)
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
