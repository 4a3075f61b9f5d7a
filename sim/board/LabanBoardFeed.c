/**
 * @file LabanBoardFeed.c
 * @brief Loading the feed file and finding the record in force at a cycle.
 */
#include "LabanBoardFeed.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint32_t U32(const uint8_t *p) {
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static uint64_t U64(const uint8_t *p) {
    return (uint64_t)U32(p) | ((uint64_t)U32(p + 4) << 32);
}

bool LabanBoardFeedLoad(LabanBoardFeed *feed, const char *path, const uint32_t frequency, char *error,
                        const size_t errorSize) {
    memset(feed, 0, sizeof *feed);
    FILE *file = fopen(path, "rb");
    if (file == NULL) {
        snprintf(error, errorSize, "cannot open the feed %s: %s", path, strerror(errno));
        return false;
    }
    uint8_t header[LABAN_BOARD_FEED_HEADER_BYTES];
    if (fread(header, 1, sizeof header, file) != sizeof header ||
        memcmp(header, LABAN_BOARD_FEED_MAGIC, 8) != 0) {
        snprintf(error, errorSize, "%s is not a feed file (no %s header): write it with laban.firmware.write_feed",
                 path, LABAN_BOARD_FEED_MAGIC);
        fclose(file);
        return false;
    }
    const uint32_t headerBytes = U32(header + 8);
    feed->tickHz = U32(header + 12);
    const uint32_t mpuCount = U32(header + 16);
    const uint32_t magCount = U32(header + 20);
    feed->mpuPeriod = U32(header + 24);
    feed->mpuSampleRateDivider = header[28];
    feed->mpuConfig = header[29];
    feed->mpuGyroConfig = header[30];
    feed->mpuAccelConfig = header[31];
    const unsigned mpuBytes = (unsigned)header[32] | ((unsigned)header[33] << 8);
    const unsigned magBytes = (unsigned)header[34] | ((unsigned)header[35] << 8);
    if (headerBytes != LABAN_BOARD_FEED_HEADER_BYTES || mpuBytes != LABAN_BOARD_FEED_MPU_RECORD_BYTES ||
        magBytes != LABAN_BOARD_FEED_MAG_RECORD_BYTES) {
        snprintf(error, errorSize, "%s has another layout (header %u, records %u and %u bytes; this harness reads %u, "
                 "%u and %u): rewrite it with this version of laban.firmware.write_feed", path, headerBytes, mpuBytes,
                 magBytes, LABAN_BOARD_FEED_HEADER_BYTES, LABAN_BOARD_FEED_MPU_RECORD_BYTES,
                 LABAN_BOARD_FEED_MAG_RECORD_BYTES);
        fclose(file);
        return false;
    }
    if (feed->tickHz != frequency) {
        snprintf(error, errorSize, "%s was written for a %u Hz board and this one runs at %u Hz: write the feed "
                 "with frequency_hz=%u (its times are CPU cycles)", path, feed->tickHz, frequency, frequency);
        fclose(file);
        return false;
    }
    feed->mpu = calloc(mpuCount > 0 ? mpuCount : 1, sizeof *feed->mpu);
    feed->mag = calloc(magCount > 0 ? magCount : 1, sizeof *feed->mag);
    if (feed->mpu == NULL || feed->mag == NULL) {
        snprintf(error, errorSize, "no memory for the feed %s (%u + %u records)", path, mpuCount, magCount);
        fclose(file);
        return false;
    }
    uint8_t record[LABAN_BOARD_FEED_MAG_RECORD_BYTES];
    for (uint32_t i = 0; i < mpuCount; ++i) {
        if (fread(record, 1, LABAN_BOARD_FEED_MPU_RECORD_BYTES, file) != LABAN_BOARD_FEED_MPU_RECORD_BYTES) {
            snprintf(error, errorSize, "%s ends inside MPU6050 record %u of %u: the file is cut short", path, i,
                     mpuCount);
            fclose(file);
            return false;
        }
        feed->mpu[i].cycle = U64(record);
        memcpy(feed->mpu[i].burst, record + 8, LABAN_BOARD_MPU_BURST);
        if (i > 0 && feed->mpu[i].cycle <= feed->mpu[i - 1].cycle) {
            snprintf(error, errorSize, "%s: MPU6050 record %u is not later than the one before it", path, i);
            fclose(file);
            return false;
        }
    }
    for (uint32_t i = 0; i < magCount; ++i) {
        if (fread(record, 1, LABAN_BOARD_FEED_MAG_RECORD_BYTES, file) != LABAN_BOARD_FEED_MAG_RECORD_BYTES) {
            snprintf(error, errorSize, "%s ends inside magnetometer record %u of %u: the file is cut short", path, i,
                     magCount);
            fclose(file);
            return false;
        }
        LabanBoardMagRecord *m = &feed->mag[i];
        m->cycle = U64(record);
        memcpy(m->hmc, record + 8, sizeof m->hmc);
        memcpy(m->qmc, record + 56, sizeof m->qmc);
        memcpy(m->qmcOverflow, record + 68, sizeof m->qmcOverflow);
        m->qmcTemperature = (int16_t)((unsigned)record[70] | ((unsigned)record[71] << 8));
        if (i > 0 && m->cycle <= feed->mag[i - 1].cycle) {
            snprintf(error, errorSize, "%s: magnetometer record %u is not later than the one before it", path, i);
            fclose(file);
            return false;
        }
    }
    if (fgetc(file) != EOF) {
        snprintf(error, errorSize, "%s has bytes after its %u + %u records: it is not one feed file", path, mpuCount,
                 magCount);
        fclose(file);
        return false;
    }
    fclose(file);
    feed->mpuCount = mpuCount;
    feed->magCount = magCount;
    if (mpuCount > 0) {
        feed->endCycle = feed->mpu[mpuCount - 1].cycle + (feed->mpuPeriod > 0 ? feed->mpuPeriod : 1u);
    } else if (magCount > 0) {
        feed->endCycle = feed->mag[magCount - 1].cycle + 1u;
    }
    return true;
}

static uint64_t CycleOf(const void *records, const size_t stride, const size_t index) {
    uint64_t cycle;
    memcpy(&cycle, (const char *)records + index * stride, sizeof cycle);
    return cycle;
}

/* The latest index whose cycle is <= `cycle`: from the cursor forward a few steps
 * (time only grows between queries), else by bisection. */
static size_t RecordAt(const void *records, const size_t stride, const size_t count, const uint64_t cycle,
                       size_t *cursor) {
    if (count == 0 || CycleOf(records, stride, 0) > cycle) {
        return LABAN_BOARD_FEED_NONE;
    }
    size_t i = *cursor < count ? *cursor : 0;
    size_t low = 0;
    size_t high = count; /* records[low] <= cycle < records[high] (high == count: past the end) */
    if (CycleOf(records, stride, i) > cycle) {
        high = i;
    } else {
        for (unsigned steps = 0; steps < 8 && i + 1 < count && CycleOf(records, stride, i + 1) <= cycle; ++steps) {
            ++i;
        }
        low = i;
        if (i + 1 >= count || CycleOf(records, stride, i + 1) > cycle) {
            high = low + 1;
        }
    }
    while (high - low > 1) {
        const size_t middle = low + (high - low) / 2;
        if (CycleOf(records, stride, middle) <= cycle) {
            low = middle;
        } else {
            high = middle;
        }
    }
    *cursor = low;
    return low;
}

size_t LabanBoardFeedMpuAt(const LabanBoardFeed *feed, const uint64_t cycle, size_t *cursor) {
    return RecordAt(feed->mpu, sizeof *feed->mpu, feed->mpuCount, cycle, cursor);
}

size_t LabanBoardFeedMagAt(const LabanBoardFeed *feed, const uint64_t cycle, size_t *cursor) {
    return RecordAt(feed->mag, sizeof *feed->mag, feed->magCount, cycle, cursor);
}
