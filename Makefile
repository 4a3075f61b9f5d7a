# Laban: every target sets up what it needs on a fresh Debian 12 machine (apt
# packages as root, a .venv/ with the package built from source), then runs.
# Re-running skips every step whose inputs did not change.
#
#   make demo    the main job: the real firmware on the simulated board (out/demo/index.html)
#   make test    every test: C unit tests (ctest, sanitizers; and on an emulated
#                Cortex-M3 and Cortex-M4F), the parsers fuzzed (libFuzzer), cross-target
#                builds, lint and types, Python tests
#   make firmware  the Arduino firmware and its examples (docs/firmware.md); prints
#                the main sketch's ELF
#   make bench   benchmarks, written to docs/benchmarks.md
#   make sim     the simavr runner and the AVR bench programs (docs/avr.md), the simulated
#                board and its probe sketch (docs/sim.md)

SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMPS := build/stamps

APT_PACKAGES := build-essential cmake ninja-build python3 python3-venv python3-dev \
	gcc-avr avr-libc binutils-avr gcc-arm-none-eabi libnewlib-arm-none-eabi \
	simavr libsimavr-dev libelf-dev pkg-config arduino-core-avr arduino-builder qemu-system-arm avrdude \
	nodejs npm chromium chromium-driver clang libclang-rt-dev
# Commands that show the apt packages are present (one per package group); libsimavr-dev,
# arduino-core-avr and libclang-rt-dev (libFuzzer; no command) are checked through
# pkg-config and their files below.
APT_COMMANDS := gcc g++ cmake ninja avr-gcc avr-size arm-none-eabi-gcc arm-none-eabi-size simavr pkg-config \
	arduino-builder qemu-system-arm avrdude node npm chromium chromedriver clang
# Packages not installed when their command is already there from another source
# (a Node.js from elsewhere brings its own npm, which Debian's npm package conflicts with).
APT_KEPT_IF_PRESENT := node=nodejs npm=npm
ARDUINO_HARDWARE := /usr/share/arduino/hardware

CORE_SOURCES := $(wildcard src/core/*.c src/core/*.h)
# The main sketch's ELF for the Uno: the firmware-in-the-loop tests (tests/python/test_firmware_*.py) run it.
FIRMWARE_ELF := build/firmware/LabanFirmware/LabanFirmware.ino.elf
# The firmware at 1 Mbaud, for the firmware benchmark (sim/board/probes/LabanFast).
FAST_ELF := build/firmware/LabanFast/LabanFast.ino.elf
FIRMWARE_SOURCES := $(shell find src examples/LabanFirmware -type f) library.properties library.json tools/firmware.sh
# The page of laban view (web/, docs/view.md): three.js and esbuild from web/package-lock.json,
# bundled into the package's static folder (git-ignored) before the package is built.
VIEW_STATIC := python/laban/view/static
VIEW_BUNDLE := $(VIEW_STATIC)/view.js
WEB_SOURCES := web/package.json web/package-lock.json web/build.mjs web/index.html web/style.css $(wildcard web/src/*.js)
PACKAGE_SOURCES := $(VIEW_BUNDLE) $(CORE_SOURCES) $(shell find python -name '*.py' -o -name '*.cpp' -o -name '*.h' -o -name py.typed) \
	CMakeLists.txt pyproject.toml

.PHONY: demo test bench setup sim firmware test-c test-arm test-fuzz test-targets test-lint test-python clean

# The real firmware on the simulated board: the ELF (kept even when a development build
# does not fit the Uno: the harness then gives the simulated part more flash,
# laban.firmware.sim.flash_size_for)
# and laban-board.
demo: $(STAMPS)/package build/sim/laban-board $(FIRMWARE_ELF)
	$(BIN)/laban demo

test: test-c test-arm test-fuzz test-targets test-lint test-python

bench: $(STAMPS)/package $(STAMPS)/bench-deps sim
	$(BIN)/python benchmarks/run.py --output docs/benchmarks.md

setup: $(STAMPS)/package

# --- system packages -----------------------------------------------------------
# Re-checked when this Makefile changes (a package added here reaches machines set up before).
$(STAMPS)/apt: Makefile
	@missing=""; for c in $(APT_COMMANDS); do command -v $$c >/dev/null || missing="$$missing $$c"; done; \
	$(PYTHON) -c 'import venv, ensurepip' 2>/dev/null || missing="$$missing python3-venv"; \
	pkg-config --exists simavr 2>/dev/null || missing="$$missing libsimavr-dev"; \
	test -f $(ARDUINO_HARDWARE)/arduino/avr/platform.txt || missing="$$missing arduino-core-avr"; \
	ls "$$(clang -print-resource-dir 2>/dev/null)"/lib/linux/libclang_rt.fuzzer-*.a >/dev/null 2>&1 || \
	  missing="$$missing libclang-rt-dev"; \
	if [ -n "$$missing" ]; then \
	  echo "Installing system packages (missing:$$missing)"; \
	  sudo=""; [ "$$(id -u)" -eq 0 ] || sudo="sudo"; \
	  packages=" $(APT_PACKAGES) "; for pair in $(APT_KEPT_IF_PRESENT); do \
	    command -v $${pair%%=*} >/dev/null && packages="$${packages/ $${pair#*=} / }"; done; \
	  $$sudo apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq --no-install-recommends $$packages; \
	fi
	@mkdir -p $(STAMPS) && touch $@

# --- Python environment ----------------------------------------------------------
$(STAMPS)/venv: pyproject.toml | $(STAMPS)/apt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet $$($(BIN)/python -c \
	  'import tomllib; print(" ".join(tomllib.load(open("pyproject.toml", "rb"))["build-system"]["requires"]))')
	@mkdir -p $(STAMPS) && touch $@

$(VIEW_BUNDLE): $(WEB_SOURCES) $(STAMPS)/apt
	cd web && npm ci --no-audit --no-fund --loglevel=error && npm run --silent build
	@touch $@

# `pip install .` builds laban._core from the C sources (scikit-build-core + nanobind);
# the dependencies, with the test tools, come from pyproject.toml.
$(STAMPS)/package: $(STAMPS)/venv $(PACKAGE_SOURCES)
	$(BIN)/python -m pip install --quiet --no-build-isolation ".[test]"
	@touch $@

# The reference filters the benchmarks run beside Laban's (not needed by the package).
BENCH_PACKAGES := filterpy==2.0.0 vqf==2.1.2 imufusion==1.3.3 AHRS==0.4.0
$(STAMPS)/bench-deps: $(STAMPS)/venv Makefile
	$(BIN)/python -m pip install --quiet $(BENCH_PACKAGES)
	@touch $@

# --- simavr: the runner and the AVR bench programs (sim/, docs/avr.md) ----------------
SIM_BUILD := build/sim
AVR_BUILD := $(SIM_BUILD)/avr
PROBE_BUILD := $(SIM_BUILD)/probes
AVR_CC := avr-gcc -mmcu=atmega328p
# The core's flags on every target, read from tools/check_targets.sh so that the two
# cannot differ.
CORE_FLAGS := $(shell sed -n '/^flags=(/,/)/p' tools/check_targets.sh | sed 's/^flags=(//; s/)$$//')
# Every source of a bench build sees the bench's LABAN_STAGE (one OUT to GPIOR0).
AVR_BENCH_FLAGS := $(CORE_FLAGS) -Isim -Isrc/core -include sim/avr/LabanBenchConfig.h
AVR_LINK := $(AVR_CC) -Wl,--gc-sections
AVR_HEADERS := $(wildcard src/core/*.h sim/*.h sim/avr/*.h)
AVR_CORE_OBJECTS := $(patsubst src/core/%.c,$(AVR_BUILD)/core/%.o,$(wildcard src/core/*.c))
# One bench program per estimator, the baseline (none), and the runner's own probes.
SIM_PROGRAMS := $(SIM_BUILD)/laban-sim $(foreach v,laban seed none probe pipeline,$(AVR_BUILD)/bench-$(v).elf) \
	$(AVR_BUILD)/silent.elf $(SIM_BUILD)/laban-board \
	$(foreach p,BoardProbe TwiPoll,$(PROBE_BUILD)/$(p)/$(p).ino.elf) $(FAST_ELF)

sim: $(SIM_PROGRAMS)

# Objects made by the pattern rules below are kept (make would delete them as intermediates).
.SECONDARY: $(AVR_CORE_OBJECTS) $(foreach v,laban seed none,$(AVR_BUILD)/estimator-$(v).o)

$(SIM_BUILD)/laban-sim: sim/LabanSimRunner.c sim/LabanBenchMailbox.h $(STAMPS)/apt
	@mkdir -p $(@D)
	gcc -std=c99 -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -O2 -Isim \
	  $$(pkg-config --cflags simavr | sed 's/-I/-isystem /g') $< -o $@ $$(pkg-config --libs simavr)

# The simulated board (sim/board/, docs/sim.md): the firmware-in-the-loop harness.
BOARD_SOURCES := $(wildcard sim/board/*.c sim/board/*.h)
$(SIM_BUILD)/laban-board: $(BOARD_SOURCES) $(STAMPS)/apt
	@mkdir -p $(@D)
	gcc -std=c99 -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -O2 -Isim/board \
	  $$(pkg-config --cflags simavr | sed 's/-I/-isystem /g') $(filter %.c,$^) -o $@ $$(pkg-config --libs simavr)

# Sketches built as the Arduino IDE builds them for an Uno, with Debian's Arduino core
# (-DDECIMAL_DIG=9: gcc-avr 5.4 lacks it and the 1.8 core needs it). The folder name
# must be the sketch's name; the ELF is BUILD/<Name>/<Name>.ino.elf.
ARDUINO_LIBRARIES := $(SIM_BUILD)/arduino-libraries
ARDUINO_BUILDER := arduino-builder -hardware $(ARDUINO_HARDWARE) -hardware /usr/share/arduino-builder \
	-tools /usr/share/arduino-builder -fqbn arduino:avr:uno -prefs compiler.cpp.extra_flags=-DDECIMAL_DIG=9
$(PROBE_BUILD)/%.ino.elf: sim/board/probes/%.ino $(STAMPS)/apt
	@mkdir -p $(@D) $(ARDUINO_LIBRARIES)
	@$(ARDUINO_BUILDER) -libraries $(ARDUINO_LIBRARIES) -build-path $(abspath $(@D)) -compile $< \
	  > $(@D)/build.log 2>&1 || { cat $(@D)/build.log >&2; exit 1; }
	@tail -n 2 $(@D)/build.log

$(AVR_BUILD)/core/%.o: src/core/%.c $(AVR_HEADERS) tools/check_targets.sh $(STAMPS)/apt
	@test -n "$(CORE_FLAGS)" || { echo "error: no flags=(...) in tools/check_targets.sh: the AVR flags come from there" >&2; exit 1; }
	@mkdir -p $(@D)
	$(AVR_CC) $(AVR_BENCH_FLAGS) -c $< -o $@

$(AVR_BUILD)/%.o: sim/avr/%.c $(AVR_HEADERS) tools/check_targets.sh $(STAMPS)/apt
	@mkdir -p $(@D)
	$(AVR_CC) $(AVR_BENCH_FLAGS) -c $< -o $@

$(AVR_BUILD)/estimator-%.o: sim/avr/LabanBenchEstimator.c $(AVR_HEADERS) tools/check_targets.sh $(STAMPS)/apt
	@mkdir -p $(@D)
	$(AVR_CC) $(AVR_BENCH_FLAGS) -DLABAN_BENCH_$$(echo $* | tr a-z A-Z) -c $< -o $@

$(AVR_BUILD)/probes/%.o: sim/avr/probes/%.c $(AVR_HEADERS) tools/check_targets.sh $(STAMPS)/apt
	@mkdir -p $(@D)
	$(AVR_CC) $(AVR_BENCH_FLAGS) -c $< -o $@

# Linked with avr-libc's float library (-lm), as the Arduino IDE links sketches; the
# map file is where avr_bench.py reads the flash per object.
$(AVR_BUILD)/bench-%.elf: $(AVR_BUILD)/LabanBench.o $(AVR_BUILD)/estimator-%.o $(AVR_CORE_OBJECTS)
	$(AVR_LINK) -Wl,-Map=$(@:.elf=.map) -o $@ $^ -lm

$(AVR_BUILD)/bench-probe.elf: $(AVR_BUILD)/LabanBench.o $(AVR_BUILD)/probes/LabanBenchProbe.o
	$(AVR_LINK) -Wl,-Map=$(@:.elf=.map) -o $@ $^ -lm

$(AVR_BUILD)/silent.elf: $(AVR_BUILD)/probes/LabanSilent.o
	$(AVR_LINK) -o $@ $^

# The firmware's per-sample stages outside the estimator (decode and calibration, the
# ATT and RAW lines), for benchmarks/firmware.py.
$(AVR_BUILD)/bench-pipeline.elf: $(AVR_BUILD)/LabanBench.o $(AVR_BUILD)/LabanBenchPipeline.o $(AVR_CORE_OBJECTS)
	$(AVR_LINK) -Wl,-Map=$(@:.elf=.map) -o $@ $^ -lm

# The firmware at 1 Mbaud (benchmarks/firmware.py): the library built as make firmware
# builds it (tools/firmware.sh), kept when it does not fit the Uno, as the tests' ELF is.
$(FAST_ELF): sim/board/probes/LabanFast/LabanFast.ino $(FIRMWARE_SOURCES) $(STAMPS)/apt
	tools/firmware.sh --quiet --allow-oversize $< || { rm -f $@; exit 1; }

# --- the C unit tests on an emulated Cortex-M (tests/arm, README's Tests) ----------
# Every tests/c/test_*.c, unchanged, with the core, for two CPUs of QEMU's Arm MPS2
# boards: the Cortex-M3 of mps2-an385 (float in software) and the Cortex-M4F of
# mps2-an386 (single-precision FPU, hard-float ABI). newlib with semihosting (rdimon)
# carries the output and the exit status to the host; tests/arm/ has the start-up
# code, the linker script of the boards' memory and the runner.
ARM_BUILD := build/arm
ARM_CPUS := cortex-m3 cortex-m4f
ARM_CC_cortex-m3 := arm-none-eabi-gcc -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
ARM_MACHINE_cortex-m3 := mps2-an385
ARM_CC_cortex-m4f := arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
ARM_MACHINE_cortex-m4f := mps2-an386
ARM_TESTS := $(basename $(notdir $(wildcard tests/c/test_*.c)))
# The core as on the other targets (tools/check_targets.sh), with the host build's
# -fno-math-errno (CMakeLists.txt); the tests and the start-up as ctest builds the tests.
ARM_CORE_FLAGS := $(CORE_FLAGS) -fno-math-errno
ARM_TEST_FLAGS := -std=c99 -Wall -Wextra -Werror -Os -ffunction-sections -fdata-sections
ARM_LINK_FLAGS := -nostartfiles -specs=rdimon.specs -T tests/arm/mps2.ld -Wl,--gc-sections -Wl,--fatal-warnings
ARM_HEADERS := $(wildcard src/core/*.h tests/c/*.h)
# Seconds a test program may run under QEMU before it counts as hung (the slowest takes
# under a minute).
ARM_TIMEOUT ?= 180

# $(call ARM_RULES,cpu): the objects and test programs of one CPU.
define ARM_RULES
$(ARM_BUILD)/$(1)/core/%.o: src/core/%.c $(ARM_HEADERS) tools/check_targets.sh $(STAMPS)/apt
	@test -n "$(CORE_FLAGS)" || { echo "error: no flags=(...) in tools/check_targets.sh: the ARM flags come from there" >&2; exit 1; }
	@mkdir -p $$(@D)
	$(ARM_CC_$(1)) $(ARM_CORE_FLAGS) -Isrc/core -c $$< -o $$@

$(ARM_BUILD)/$(1)/%.o: tests/c/%.c $(ARM_HEADERS) $(STAMPS)/apt
	@mkdir -p $$(@D)
	$(ARM_CC_$(1)) $(ARM_TEST_FLAGS) -Isrc/core -Itests/c -c $$< -o $$@

$(ARM_BUILD)/$(1)/LabanArmStartup.o: tests/arm/LabanArmStartup.c $(STAMPS)/apt
	@mkdir -p $$(@D)
	$(ARM_CC_$(1)) $(ARM_TEST_FLAGS) -Wdouble-promotion -Wshadow -Wstrict-prototypes -c $$< -o $$@

$(ARM_BUILD)/$(1)/liblaban_core.a: $(patsubst src/core/%.c,$(ARM_BUILD)/$(1)/core/%.o,$(wildcard src/core/*.c))
	rm -f $$@ && arm-none-eabi-ar rcs $$@ $$^

$(ARM_BUILD)/$(1)/%.elf: $(ARM_BUILD)/$(1)/%.o $(ARM_BUILD)/$(1)/LabanArmStartup.o $(ARM_BUILD)/$(1)/liblaban_core.a \
		tests/arm/mps2.ld
	$(ARM_CC_$(1)) $(ARM_LINK_FLAGS) -o $$@ $$(filter %.o %.a,$$^) -lm

# Objects made by the pattern rules are kept (make would delete them as intermediates).
.SECONDARY: $(foreach t,$(ARM_TESTS),$(ARM_BUILD)/$(1)/$(t).o) \
	$(patsubst src/core/%.c,$(ARM_BUILD)/$(1)/core/%.o,$(wildcard src/core/*.c))
endef
$(foreach cpu,$(ARM_CPUS),$(eval $(call ARM_RULES,$(cpu))))

ARM_PROGRAMS := $(foreach cpu,$(ARM_CPUS),$(foreach t,$(ARM_TESTS),$(ARM_BUILD)/$(cpu)/$(t).elf))

# --- tests -------------------------------------------------------------------------
test-c: $(STAMPS)/apt
	cmake -S . -B build/c -G Ninja -DCMAKE_BUILD_TYPE=Debug -DLABAN_SANITIZE=ON >/dev/null
	cmake --build build/c
	ctest --test-dir build/c --output-on-failure

# The firmware's parsers fuzzed on the host (tests/fuzz, README's Tests): the command
# reader and parser, the number reader, the $LBCAL parser and the whole input path of
# LabanDevice, built with clang's libFuzzer, ASan and UBSan, FUZZ_SECONDS each (two at a
# time), from the seed corpus in tests/fuzz/corpus with a fixed seed. Any crash,
# sanitizer report, leak, broken invariant or input running over 10 s fails the target.
FUZZERS := fuzz_command fuzz_number fuzz_cal_text fuzz_device
FUZZ_SECONDS ?= 20
test-fuzz: $(STAMPS)/apt
	cmake -S . -B build/fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLABAN_FUZZ=ON >/dev/null
	cmake --build build/fuzz
	tests/fuzz/run.sh --seconds $(FUZZ_SECONDS) --jobs 2 build/fuzz $(FUZZERS)

test-arm: $(ARM_PROGRAMS)
	tests/arm/run.sh --timeout $(ARM_TIMEOUT) $(foreach cpu,$(ARM_CPUS),--machine $(ARM_MACHINE_$(cpu)) \
	  $(foreach t,$(ARM_TESTS),$(ARM_BUILD)/$(cpu)/$(t).elf))

test-targets: $(STAMPS)/apt
	tools/check_targets.sh

test-lint: $(STAMPS)/package
	$(BIN)/ruff check python tests/python benchmarks sim tools
	$(BIN)/ruff format --check python tests/python benchmarks sim tools
	$(BIN)/mypy --config-file pyproject.toml -p laban
	$(BIN)/mypy --config-file pyproject.toml sim/avr_bench.py benchmarks/firmware.py tools/draw_wiring.py

test-python: $(STAMPS)/package sim $(FIRMWARE_ELF)
	$(BIN)/python -m pytest

clean:
	rm -rf build out

# --- the Arduino firmware (src/, examples/; docs/firmware.md) -------------------------
# Built as the Arduino IDE builds sketches (arduino-builder, the Uno, -Os -flto), with
# Debian's gcc-avr and arduino-core-avr. The main sketch is the last one printed.
FIRMWARE_EXAMPLES := RawLogger Plotter CalibrationHelper LabanFirmware

firmware: $(STAMPS)/apt
	@test -d /usr/share/arduino/hardware/arduino/avr || { echo "error: arduino-core-avr is missing: run 'make setup' as root (or sudo)" >&2; exit 1; }
	tools/firmware.sh $(FIRMWARE_EXAMPLES)

# The tests' ELF. One that does not fit the Uno is kept too, with a warning: the
# firmware-in-the-loop tests then run it on a simulated ATmega328P given more flash
# (tests/python/firmware_sim.py says so in every run), while make firmware fails; the
# main sketch fits today, and runs with the part's own 32 KB.
$(FIRMWARE_ELF): $(FIRMWARE_SOURCES) $(STAMPS)/apt
	tools/firmware.sh --allow-oversize LabanFirmware || { rm -f $@; exit 1; }
