# C unit tests of the core: one executable per module, each a ctest test. The Makefile's
# test-arm builds every test_*.c here for an emulated Cortex-M3 and Cortex-M4F too (tests/arm).
set(LABAN_C_TESTS test_mpu6050 test_hmc5883l test_qmc5883l test_attitude test_kalman2 test_quaternion
                   test_earth test_stillness test_filter
                   test_seed_filter test_smooth test_sensors test_command test_number test_cal_text test_cal_store)

foreach(test_name IN LISTS LABAN_C_TESTS)
  add_executable(${test_name} ${test_name}.c)
  target_link_libraries(${test_name} PRIVATE laban_core)
  target_compile_options(${test_name} PRIVATE -Wall -Wextra -Werror)
  if(LABAN_SANITIZE)
    target_compile_options(${test_name} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all)
    target_link_options(${test_name} PRIVATE -fsanitize=address,undefined)
  endif()
  add_test(NAME ${test_name} COMMAND ${test_name})
endforeach()

if(LABAN_SANITIZE)
  target_compile_options(laban_core PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
