"""Flashing the firmware onto an Uno or a Nano with avrdude (`laban flash`).

    plan = plan_flash("/dev/ttyACM0", hex_file)       # refuses a build that does not fit
    print(plan.commands()[0])                         # --dry-run: the exact avrdude command
    result = flash(plan)                              # tries 115200 (Uno), then 57600 (old Nano)

Where users trip: the Uno's bootloader (optiboot) talks at 115200 baud, an old Nano's
(ATmegaBOOT) at 57600, so both are tried and the one that answered is named. When the
reset into the bootloader fails (no auto-reset, a wrong board), avrdude reads the
sketch's own output instead and says only "not in sync: resp=0x24": the flasher then
opens the port as every command does (connect.wait_banner) and, when the Laban
firmware's banner comes, says that the firmware answers but its bootloader did not.
After flashing it reads the banner back and reports the version and the chips.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

from .connect import BANNER_TIMEOUT, Banner, BoardError, connect
from .sim import UNO_FLASH, program_size

__all__ = ["BOOTLOADER_BAUDS", "FlashError", "FlashPlan", "FlashResult", "build_firmware", "flash", "plan_flash"]

#: The bootloaders' baud rates, in the order tried: the Uno's optiboot, then the old
#: Nano's ATmegaBOOT (boards.txt: uno.upload.speed, nano.menu.cpu.atmega328old).
BOOTLOADER_BAUDS = {115200: "the Uno's bootloader (optiboot)", 57600: "an old Nano's bootloader (ATmegaBOOT)"}
#: The sketch that `laban flash` builds.
SKETCH = "LabanFirmware"

_RESPONSE = re.compile(r"resp=0x([0-9a-fA-F]{2})")


class FlashError(BoardError):
    """Flashing could not be done: one line naming the cause and the fix."""


@dataclass(frozen=True)
class FlashPlan:
    """What `flash` will do: the image, the port and the baud rates to try."""

    port: str
    image: Path  #: the Intel HEX file avrdude writes
    bauds: tuple[int, ...] = tuple(BOOTLOADER_BAUDS)
    size: int | None = None  #: program bytes (flash), when the ELF was measured
    attempts: int | None = None  #: avrdude's sync attempts per baud (its default: 10)

    def command(self, baud: int) -> list[str]:
        """The avrdude command for one baud rate."""
        command = ["avrdude", "-c", "arduino", "-p", "atmega328p", "-P", self.port, "-b", str(baud)]
        if self.attempts is not None:
            command += ["-x", f"attempts={self.attempts}"]
        return [*command, "-U", f"flash:w:{self.image}:i"]

    def commands(self) -> list[str]:
        """Each command as a shell line, in the order they are tried."""
        return [" ".join(_quote(part) for part in self.command(baud)) for baud in self.bauds]


def _quote(part: str) -> str:
    return part if re.fullmatch(r"[\w@%+=:,./-]+", part) else "'" + part.replace("'", "'\\''") + "'"


@dataclass
class FlashResult:
    """What happened: which baud rate answered and what the board said after."""

    baud: int
    banner: Banner | None
    output: str = ""
    tried: list[int] = field(default_factory=list)

    def report(self) -> str:
        who = BOOTLOADER_BAUDS.get(self.baud, f"the bootloader at {self.baud} baud")
        text = f"flashed at {self.baud} baud: {who} answered"
        if self.banner is None:
            return text + "; no Laban banner came back (open laban monitor to see what the board says)"
        return text + f"; the board answers as {self.banner.describe()}"


def build_firmware(root: Path | None = None) -> Path:
    """Builds the main sketch (tools/firmware.sh, as `make firmware`) and returns its ELF."""
    root = Path.cwd() if root is None else root
    script = root / "tools" / "firmware.sh"
    if not script.is_file():
        raise FlashError(
            "laban flash builds the firmware from the Laban repository: run it at the repository's root, "
            "or give the image with --firmware FILE.elf|FILE.hex"
        )
    done = subprocess.run(
        [str(script), "--quiet", "--allow-oversize", SKETCH], cwd=root, capture_output=True, text=True, check=False
    )
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["(no output)"])[-1]
        raise FlashError(f"the firmware did not build: {last}")
    return root / done.stdout.strip().splitlines()[-1]


def plan_flash(
    port: str, firmware: Path, *, baud: int | None = None, attempts: int | None = None, check_size: bool = True
) -> FlashPlan:
    """The flash plan for an ELF (its .hex beside it, as the Arduino build writes it) or a
    HEX file. An ELF over the Uno's flash is refused (FlashError) unless check_size is
    False (--dry-run prints the command all the same)."""
    firmware = Path(firmware)
    size = None
    if firmware.suffix == ".elf":
        try:
            size = program_size(firmware)[0]
        except FileNotFoundError:
            raise FlashError(
                "avr-size is not installed: apt-get install binutils-avr (make setup installs it)"
            ) from None
        image = firmware.with_suffix(".hex")
        if check_size and size > UNO_FLASH:
            raise FlashError(
                f"{firmware.name} is {size} B, over the Uno's {UNO_FLASH} B of flash (32 KB less the bootloader): "
                "it cannot be flashed; make firmware reports what is over, and a smaller build is needed"
            )
        if not image.is_file():
            raise FlashError(f"no {image.name} beside {firmware}: build it with make firmware")
    elif firmware.suffix == ".hex":
        image = firmware
        size = hex_size(image)
        if check_size and size > UNO_FLASH:
            raise FlashError(
                f"{firmware.name} holds {size} B, over the Uno's {UNO_FLASH} B of flash (32 KB less the bootloader): "
                "it cannot be flashed"
            )
    else:
        raise FlashError(f"{firmware}: give the firmware as an .elf (with its .hex beside it) or an Intel .hex file")
    bauds = (baud,) if baud is not None else tuple(BOOTLOADER_BAUDS)
    return FlashPlan(port, image, bauds, size, attempts)


def hex_size(path: Path) -> int:
    """The bytes an Intel HEX file writes (its data records); FlashError when it is not one."""
    total = 0
    for number, line in enumerate(path.read_text(encoding="latin-1").splitlines(), 1):
        line = line.strip()
        if not line:
            continue
        if not line.startswith(":") or len(line) < 11:
            raise FlashError(f"{path}:{number}: not an Intel HEX record: is {path.name} the .hex of a build?")
        if line[7:9] == "00":
            total += int(line[1:3], 16)
    return total


def _responses(output: str) -> bytes:
    """The bytes avrdude got instead of the bootloader's sync answer."""
    return bytes(int(value, 16) for value in _RESPONSE.findall(output))


def _last_line(output: str) -> str:
    lines = [line.strip() for line in output.splitlines() if line.strip() and "TIOCM" not in line]
    sync = [line for line in lines if "not in sync" in line or "not responding" in line]
    errors = [line for line in lines if "error" in line]
    return (sync or errors or lines or ["(no output)"])[-1]


def flash(plan: FlashPlan, *, banner_timeout: float = BANNER_TIMEOUT) -> FlashResult:
    """Runs avrdude at each baud rate of the plan until one answers, then reads the
    board's banner back. Raises FlashError naming what went wrong: avrdude missing, the
    port missing, no bootloader answering (and whether the Laban firmware did)."""
    if shutil.which("avrdude") is None:
        raise FlashError("avrdude is not installed: apt-get install avrdude (make setup installs it)")
    tried: list[int] = []
    outputs: list[str] = []
    for baud in plan.bauds:
        tried.append(baud)
        done = subprocess.run(plan.command(baud), capture_output=True, text=True, check=False)
        output = done.stdout + done.stderr
        outputs.append(output)
        if done.returncode == 0:
            banner = read_back(plan.port, banner_timeout)
            return FlashResult(baud, banner, output, tried)
        if "can't open device" in output or "No such file" in output:
            raise FlashError(
                f"no serial port {plan.port}: is the board plugged in? (Linux: ls /dev/ttyUSB* /dev/ttyACM*)"
            )
    last = _last_line(outputs[-1])
    bauds = " and ".join(str(b) for b in tried)
    seen = _responses("".join(outputs))
    answered: Banner | None
    try:
        answered = read_back(plan.port, banner_timeout)
    except BoardError:
        answered = None
    if answered is not None:
        raise FlashError(
            f"the board on {plan.port} answers as {answered.describe()}; its bootloader did not (at {bauds} baud, "
            f"avrdude read the sketch's own output{_shown(seen)}: {last}): press the board's reset button just as "
            "avrdude starts, check the board (Uno, or Nano with the old bootloader: --baud 57600), or a cable "
            "without DTR"
        )
    raise FlashError(
        f"no bootloader answered on {plan.port} at {bauds} baud ({last}): check the port, the board "
        "(an Uno's bootloader talks at 115200, an old Nano's at 57600) and press reset just as avrdude starts"
    )


def _shown(seen: bytes) -> str:
    """What avrdude got, for people: resp=0x24 is the "$" that starts every Laban line."""
    if not seen:
        return ""
    first = seen[:1].decode("latin-1")
    return f", {first!r} (0x{seen[0]:02x})" + (" as a Laban line starts" if first == "$" else "")


def read_back(port: str, timeout: float = BANNER_TIMEOUT) -> Banner:
    """Opens the port (resetting the board) and waits for the banner (connect)."""
    with connect(port, timeout=timeout) as (_, banner):
        return banner
