# Laban: one portable C99 core (src/core), built here
#   - as a static library with its C unit tests (ctest), when configured directly;
#   - into the Python extension laban._core, when scikit-build-core drives the build
#     (`pip install .`).
cmake_minimum_required(VERSION 3.15...3.31)
project(laban LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

file(GLOB LABAN_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.c")
set(LABAN_STRICT_C_FLAGS -Wall -Wextra -Werror -Wdouble-promotion -Wshadow -Wstrict-prototypes)

add_library(laban_core STATIC ${LABAN_CORE_SOURCES})
target_include_directories(laban_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src/core")
target_compile_options(laban_core PRIVATE ${LABAN_STRICT_C_FLAGS})
# The core never reads errno: let sqrtf compile to one instruction instead of a libm call.
target_compile_options(laban_core PRIVATE -fno-math-errno)
set_target_properties(laban_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
find_library(LABAN_MATH_LIBRARY m)
if(LABAN_MATH_LIBRARY)
  target_link_libraries(laban_core PUBLIC ${LABAN_MATH_LIBRARY})
endif()

if(SKBUILD)
  enable_language(CXX)
  # The batch paths call small core functions per sample: let the linker inline them.
  include(CheckIPOSupported)
  check_ipo_supported(RESULT LABAN_IPO OUTPUT LABAN_IPO_MESSAGE LANGUAGES C CXX)
  if(LABAN_IPO)
    set_property(TARGET laban_core PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
  endif()
  # Inside the module the core's functions need not be visible or interposable: calls
  # between them (LabanFilterRun -> LabanFilterUpdate) are then direct and can be inlined.
  set_target_properties(laban_core PROPERTIES C_VISIBILITY_PRESET hidden)
  target_compile_options(laban_core PRIVATE -fno-semantic-interposition)
  set(CMAKE_CXX_STANDARD 17)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
    OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  file(GLOB LABAN_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/python/bindings/*.cpp")
  nanobind_add_module(_core NB_STATIC ${LABAN_BINDING_SOURCES})
  target_link_libraries(_core PRIVATE laban_core)
  if(LABAN_IPO)
    set_property(TARGET _core PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
  endif()
  install(TARGETS _core LIBRARY DESTINATION laban)
  # Type stub generated from the compiled module itself, so it cannot drift.
  nanobind_add_stub(_core_stub MODULE _core OUTPUT _core.pyi PYTHON_PATH $<TARGET_FILE_DIR:_core> DEPENDS _core)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/_core.pyi" DESTINATION laban)
else()
  option(LABAN_SANITIZE "Build the C tests with AddressSanitizer and UBSan" ON)
  # The fuzz harnesses (tests/fuzz, clang's libFuzzer) instead of the C tests.
  option(LABAN_FUZZ "Build the libFuzzer harnesses of tests/fuzz (needs clang)" OFF)
  if(LABAN_FUZZ)
    add_subdirectory(tests/fuzz)
  else()
    include(CTest)
    add_subdirectory(tests/c)
  endif()
endif()
