/**
 * @file LabanText.h
 * @brief Lists of names kept in flash (LabanConfig.h's LABAN_FLASH): "first\0second\0".
 */
#ifndef LABAN_TEXT_H
#define LABAN_TEXT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The index-th text (from 0) of a list of NUL-ended texts in flash; no bound check:
 *  the caller's index is below the list's length. */
const char *LabanTextListItem(const char *listFlash, uint8_t index);

#ifdef __cplusplus
}
#endif

#endif
