/**
 * @file Laban.h
 * @brief Arduino umbrella header: the portable core (src/core) and, in a sketch, the
 *        firmware's board glue (LabanBoard).
 *
 * Sketches include <Laban.h>. The core is plain C99 with extern "C" guards, so it
 * is compiled by the Arduino build as C and used from C++ sketches as is.
 */
#ifndef LABAN_H
#define LABAN_H

#include "core/LabanCore.h"

#if defined(ARDUINO) && defined(__cplusplus)
#include "LabanBoard.h"
#endif

#endif
