"""The smartphone benchmark of Michel, Genevès, Fourati and Layaïda, "On Attitude
Estimation with Smartphones", PerCom 2017 (hal-01376745; CeCILL 2.1): its Android
and iOS trials as Laban logs with aligned optical truth.

- laban.tyrex.textfiles: the phone's text files, checked line by line;
- laban.tyrex.phone: one recording (Android or iOS) on the gyroscope's time base, in
  m/s², rad/s and µT;
- laban.tyrex.catalogue: the authors' list of trials (AttitudeBenchmarks.m);
- laban.tyrex.calibrate: the day's calibration, by Laban's own fits;
- laban.tyrex.mocap: the motion capture (QTM .mat), interpolated by slerp;
- laban.tyrex.alignment: phone → rigid body and room → Earth, the time check;
- laban.tyrex.checks: the frame check (+g upward in the gyroscope's and magnetometer's frame);
- laban.tyrex.trial: all of it for one trial (``laban import tyrex``).
"""

from .calibrate import SensorCalibration, benchmark_place, own_calibration, phone_calibration
from .catalogue import CatalogueEntry, TrialName, read_catalogue
from .checks import FrameCheck, FrameCheckError
from .phone import ANDROID, IOS, recording_platform
from .trial import TyrexImport, import_tyrex

__all__ = [
    "ANDROID",
    "IOS",
    "CatalogueEntry",
    "FrameCheck",
    "FrameCheckError",
    "SensorCalibration",
    "TrialName",
    "TyrexImport",
    "benchmark_place",
    "import_tyrex",
    "own_calibration",
    "phone_calibration",
    "read_catalogue",
    "recording_platform",
]
