/**
 * @file LabanBoardFeed.h
 * @brief The feed: the digital twin's register bytes per simulated time step, written
 *        by laban.firmware.feed (python/laban/firmware/feed.py) and read whole here.
 *
 * File layout (little-endian, packed):
 *   header, 64 bytes: magic "LBFEED01"; u32 header size (64); u32 tick rate in Hz (the
 *   board's clock: times are in CPU cycles); u32 MPU6050 record count; u32
 *   magnetometer record count; u32 the twin's MPU6050 sample period in cycles; u8 the
 *   twin's SMPLRT_DIV, CONFIG, GYRO_CONFIG, ACCEL_CONFIG; u16 MPU6050 record size (22);
 *   u16 magnetometer record size (72); zeros to 64 bytes.
 *   MPU6050 records, by time: u64 cycle; the 14-byte burst from ACCEL_XOUT_H (0x3B).
 *   Magnetometer records, by time (each the instant the chip's data registers take the
 *   new sample: measurement + conversion time): u64 cycle; the HMC5883L's 6 data bytes
 *   (0x03.., X Z Y, MSB first) for each of its 8 gains (CRB GN = 0..7); the QMC5883L's 6
 *   data bytes (0x00.., X Y Z, LSB first) for its ranges ±2 G and ±8 G; the QMC5883L's
 *   overflow flag (OVL) per range; its temperature count (i16).
 */
#ifndef LABAN_BOARD_FEED_H
#define LABAN_BOARD_FEED_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define LABAN_BOARD_FEED_MAGIC "LBFEED01"
#define LABAN_BOARD_FEED_HEADER_BYTES 64u
#define LABAN_BOARD_MPU_BURST 14u
#define LABAN_BOARD_HMC_GAINS 8u
#define LABAN_BOARD_QMC_RANGES 2u
#define LABAN_BOARD_MAG_DATA 6u
#define LABAN_BOARD_FEED_MPU_RECORD_BYTES 22u
#define LABAN_BOARD_FEED_MAG_RECORD_BYTES 72u
/** No record at or before the time asked. */
#define LABAN_BOARD_FEED_NONE ((size_t)-1)

typedef struct {
    uint64_t cycle;
    uint8_t burst[LABAN_BOARD_MPU_BURST];
} LabanBoardMpuRecord;

typedef struct {
    uint64_t cycle;
    uint8_t hmc[LABAN_BOARD_HMC_GAINS][LABAN_BOARD_MAG_DATA];
    uint8_t qmc[LABAN_BOARD_QMC_RANGES][LABAN_BOARD_MAG_DATA];
    uint8_t qmcOverflow[LABAN_BOARD_QMC_RANGES];
    int16_t qmcTemperature;
} LabanBoardMagRecord;

typedef struct {
    uint32_t tickHz;
    uint64_t mpuPeriod; /**< cycles between the twin's MPU6050 samples (0: no MPU6050 records) */
    uint8_t mpuSampleRateDivider, mpuConfig, mpuGyroConfig, mpuAccelConfig;
    LabanBoardMpuRecord *mpu;
    size_t mpuCount;
    LabanBoardMagRecord *mag;
    size_t magCount;
    /** The first cycle with no new sample: after the last MPU6050 record's period (or
     *  the last magnetometer record when there are no MPU6050 records). */
    uint64_t endCycle;
} LabanBoardFeed;

/** Reads a feed file; on failure returns false with a message in `error`. */
bool LabanBoardFeedLoad(LabanBoardFeed *feed, const char *path, uint32_t frequency, char *error, size_t errorSize);

/** Index of the latest MPU6050 record at or before `cycle`, or LABAN_BOARD_FEED_NONE.
 *  `cursor` (start at 0) makes increasing queries O(1). */
size_t LabanBoardFeedMpuAt(const LabanBoardFeed *feed, uint64_t cycle, size_t *cursor);

/** The same for the magnetometer records. */
size_t LabanBoardFeedMagAt(const LabanBoardFeed *feed, uint64_t cycle, size_t *cursor);

#endif
