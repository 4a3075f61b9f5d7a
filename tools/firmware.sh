#!/usr/bin/env bash
# Builds Arduino sketches of the Laban library with Debian's Arduino toolchain, as the
# Arduino IDE 1.8 does (arduino-builder: the .ino preprocessed, the library found from
# its #include and compiled from src/ recursively, -Os -flto, the Uno's board
# definition), then prints each ELF's path, its flash and its static SRAM against the
# Uno and against the firmware's budget (75 % of 32 KB flash, 75 % of 2 KB SRAM with the
# measured peak stack counted; docs/firmware.md).
#
#   tools/firmware.sh [--quiet] [--ide] [--allow-oversize] SKETCH...   # SKETCH: a folder under examples/,
#                                                                       # or the path of a NAME/NAME.ino
#
# Laban's build adds three avr-gcc options the IDE does not pass (a library cannot set
# them): -mcall-prologues (functions save and restore registers through shared code),
# -mrelax (the linker shortens calls and jumps that reach) and -fshort-enums (an enum
# in one byte where its values fit, as the AVR's 8-bit registers prefer; every object
# of the sketch, the Arduino core's included, is built with it). Together they save
# about 2.7 kB of flash at a few cycles per call. --ide builds exactly as the IDE does,
# to see what a user who builds the example there gets.
#
# Exit status 1 when a sketch fails to build, has a warning in Laban's own sources, or
# does not fit the Uno (32,256 B flash, 2,048 B SRAM). The budget is reported, not
# enforced here: tests/python/test_firmware_budget.py asserts it with the peak stack.
set -euo pipefail
cd "$(dirname "$0")/.."

quiet=false
allow_oversize=false   # exit 0 for a sketch that builds but does not fit (reported all the same)
size_flags="-mcall-prologues -mrelax -fshort-enums"
build_root=build/firmware
while [[ "${1:-}" == --* ]]; do
  case "$1" in
    --quiet) quiet=true ;;
    --ide) size_flags=""; build_root=build/firmware-ide ;;
    --allow-oversize) allow_oversize=true ;;
    *) echo "usage: tools/firmware.sh [--quiet] [--ide] [--allow-oversize] SKETCH..." >&2; exit 2 ;;
  esac
  shift
done
[[ $# -gt 0 ]] || { echo "usage: tools/firmware.sh [--quiet] [--ide] [--allow-oversize] SKETCH..." >&2; exit 2; }

hardware=/usr/share/arduino/hardware
builder_platform=/usr/share/arduino-builder
for need in arduino-builder avr-gcc avr-size; do
  command -v "$need" >/dev/null || { echo "error: $need not found: run 'make setup' (Debian packages arduino-builder, arduino-core-avr, gcc-avr)" >&2; exit 1; }
done
[[ -d "$hardware/arduino/avr/cores/arduino" ]] || { echo "error: the Arduino AVR core is not in $hardware: apt-get install arduino-core-avr" >&2; exit 1; }

# The library as the IDE sees it in a sketchbook: a folder named after it, holding the
# repository's library files (links, so the build always sees the working tree).
libraries=build/firmware/libraries
mkdir -p "$libraries/Laban"
for item in library.properties library.json keywords.txt src examples; do
  ln -sfn "$PWD/$item" "$libraries/Laban/$item"
done

flash_limit=32256      # the Uno's flash less the bootloader (boards.txt uno.upload.maximum_size)
ram_limit=2048
flash_budget=24576     # 75 % of 32 KB
ram_budget=1536        # 75 % of 2 KB

status=0
for sketch in "$@"; do
  if [[ "$sketch" == *.ino ]]; then
    # A sketch outside examples/ (the benchmark's sim/board/probes/LabanFast): its path.
    source="$sketch"
    sketch="$(basename "$sketch" .ino)"
  else
    source="examples/$sketch/$sketch.ino"
  fi
  [[ -f "$source" ]] || { echo "error: no sketch $source" >&2; exit 2; }
  out="$build_root/$sketch"
  mkdir -p "$out"
  log="$out/build.log"
  # The link may exceed the Uno so that the size is known; it is checked below.
  if ! arduino-builder -hardware "$hardware" -hardware "$builder_platform" -tools "$builder_platform" \
      -libraries "$PWD/$libraries" -fqbn arduino:avr:uno -ide-version 10819 -warnings all \
      -build-path "$PWD/$out" \
      -prefs "compiler.cpp.extra_flags=-DDECIMAL_DIG=9 $size_flags" -prefs "compiler.c.extra_flags=$size_flags" \
      -prefs "compiler.c.elf.extra_flags=$size_flags -Wl,--defsym=__TEXT_REGION_LENGTH__=128K -Wl,-Map=$PWD/$out/$sketch.map" \
      -prefs upload.maximum_size=131072 \
      -compile "$source" >"$log" 2>&1; then
    cat "$log" >&2
    echo "error: $sketch did not build (log: $log)" >&2
    exit 1
  fi
  # Warnings in Laban's own files (the Arduino core's own are not ours to fix).
  if grep -E "(/src/|/examples/|\.ino)[^:]*:[0-9]+:[0-9]+: warning" "$log" | grep -v "/usr/share/arduino" >&2; then
    echo "error: $sketch: warnings in Laban's sources (above)" >&2
    status=1
  fi
  elf="$out/$sketch.ino.elf"
  read -r text data bss < <(avr-size "$elf" | awk 'NR == 2 {print $1, $2, $3}')
  flash=$((text + data))
  ram=$((data + bss))
  fits=yes; [[ $flash -le $flash_limit && $ram -le $ram_limit ]] || { fits=no; $allow_oversize || status=1; }
  if $quiet; then
    echo "$elf"
  else
    echo "$elf"
    printf '  flash %6d B of %d (%d %%), budget %d: %s\n' "$flash" "$flash_limit" $((100 * flash / flash_limit)) \
      "$flash_budget" "$([[ $flash -le $flash_budget ]] && echo within || echo "over by $((flash - flash_budget))")"
    printf '  SRAM  %6d B static of %d (%d %%), budget %d with the peak stack (measured in simavr by make test)\n' \
      "$ram" "$ram_limit" $((100 * ram / ram_limit)) "$ram_budget"
  fi
  if [[ $fits == no ]]; then
    if $allow_oversize; then
      echo "warning: $sketch does not fit the Uno ($flash B flash, $ram B static SRAM)" >&2
    else
      echo "error: $sketch does not fit the Uno ($flash B flash, $ram B static SRAM)" >&2
    fi
  fi
done
exit $status
