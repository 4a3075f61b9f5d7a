# libFuzzer harnesses of the firmware's parsers, compiled for the host with clang
# (README's Tests, `make test-fuzz`): one executable per harness, the core built with
# the same coverage instrumentation and sanitizers, so that libFuzzer sees the core's
# branches and ASan/UBSan stop at the first bad access. tests/fuzz/run.sh runs them.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LABAN_FUZZ needs clang (libFuzzer): configure with -DCMAKE_C_COMPILER=clang")
endif()

set(LABAN_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_compile_options(laban_core PRIVATE ${LABAN_FUZZ_FLAGS})

set(LABAN_FUZZERS fuzz_command fuzz_number fuzz_cal_text fuzz_device)
foreach(fuzzer IN LISTS LABAN_FUZZERS)
  add_executable(${fuzzer} ${fuzzer}.c)
  target_link_libraries(${fuzzer} PRIVATE laban_core)
  target_compile_options(${fuzzer} PRIVATE ${LABAN_STRICT_C_FLAGS} -fsanitize=fuzzer,address,undefined
                                           -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
