/**
 * @file LabanText.c
 * @brief Lists of names kept in flash (see the header).
 */
#include "LabanText.h"

#include "LabanConfig.h"

const char *LabanTextListItem(const char *listFlash, uint8_t index) {
    for (; index > 0; index--) {
        while (LABAN_FLASH_BYTE(listFlash) != 0) {
            listFlash++;
        }
        listFlash++;
    }
    return listFlash;
}
