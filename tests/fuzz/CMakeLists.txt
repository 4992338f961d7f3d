# libFuzzer targets (clang only), built by tests/fuzz/run.sh in build-fuzz/ with the libraries
# instrumented for coverage (-fsanitize=fuzzer-no-link) and ASan + UBSan.
foreach(target csv recording_yaml png_frame recording)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(fuzz_${target} PRIVATE tofguard_robot)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
