/**
 * @file LabanCore.h
 * @brief Umbrella header of Laban's portable C99 core: include this one.
 *
 * The core has no allocation, no globals (other than const default settings), no
 * I/O and no Arduino headers; it is compiled unchanged into the firmware, the
 * Python package and the tests. Frames and units: LabanConvention.h.
 */
#ifndef LABAN_CORE_H
#define LABAN_CORE_H

#include "LabanFilter.h"
#include "LabanSeedFilter.h"
#include "LabanSmoothFilter.h"
#include "LabanAngle.h"
#include "LabanAttitude.h"
#include "LabanAxisMap.h"
#include "LabanCalStore.h"
#include "LabanCalText.h"
#include "LabanCalibration.h"
#include "LabanCommand.h"
#include "LabanConfig.h"
#include "LabanConvention.h"
#include "LabanDevice.h"
#include "LabanEarth.h"
#include "LabanHmc5883l.h"
#include "LabanI2c.h"
#include "LabanKalman2.h"
#include "LabanLine.h"
#include "LabanText.h"
#include "LabanMath.h"
#include "LabanMpu6050.h"
#include "LabanNumber.h"
#include "LabanQmc5883l.h"
#include "LabanQuaternion.h"
#include "LabanRegister.h"
#include "LabanSensors.h"
#include "LabanStillness.h"
#include "LabanVersion.h"

#endif
