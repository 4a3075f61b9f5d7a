/*
 * RawLogger: the MPU6050's samples (and the magnetometer's when one is found) as
 * Laban RAW lines, lossless register counts, with no estimator: the smallest sketch
 * that `laban record` can read, and an example of the core's pieces used directly
 * (LabanSensors for the chips, LabanLine for the checksummed lines).
 *
 * 100 samples a second from the MPU6050's FIFO; at 115200 baud a RAW line takes about
 * 5 ms, so faster rates need a faster port (Serial.begin below).
 * Wiring: SDA -> A4, SCL -> A5, VCC -> 5V, GND -> GND.
 */
#include <Wire.h>
#include <LabanWire.h>

static void sendCharacter(void *, char character) {
    Serial.write(character);
}

static LabanI2c i2c;  // Wire, through the library's transport (LabanWireTransport)
static LabanSensorSetup sensors;
static LabanLine line;
static uint32_t sample = 0;

void setup() {
    Serial.begin(115200);
    LabanWireBegin(Wire);
    i2c = LabanWireTransport(Wire);
    LabanLineInitialise(&line, sendCharacter, NULL);
    LabanLinePrint(&line, LABAN_LINE_HELLO, LABAN_TEXT("Laban,%S,rawlogger"), LABAN_TEXT(LABAN_VERSION));

    LabanMpu6050Settings imu = LabanMpu6050DefaultSettings;
    imu.sampleRateDivider = 9;  // 1 kHz / (1 + 9) = 100 Hz
    LabanSensorsClear(&sensors);
    LabanSensorsStatus status = LabanSensorsFindImu(&i2c, &sensors);
    if (status == LABAN_SENSORS_OK) {
        delay(100);
        status = LabanSensorsConfigureImu(&i2c, &sensors, &imu);
    }
    if (status != LABAN_SENSORS_OK) {
        LabanLinePrint(&line, LABAN_LINE_ERR,
                       LABAN_TEXT("nompu,MPU6050 not usable at 0x68 or 0x69 (status %u): check SDA=A4 SCL=A5 VCC GND"),
                       (unsigned)status);
        for (;;) {
        }
    }
    if (LabanSensorsFindMagnetometer(&i2c, &sensors) != LABAN_SENSORS_OK ||
        LabanSensorsConfigureMagnetometer(&i2c, &sensors, &LabanHmc5883lDefaultSettings, &LabanQmc5883lDefaultSettings) !=
            LABAN_SENSORS_OK) {
        sensors.magChip = LABAN_MAG_NONE;
        LabanLinePrint(&line, LABAN_LINE_WARN, LABAN_TEXT("nomag,no magnetometer found: accelerometer and gyroscope only"));
    }
    LabanSensorsResetFifo(&i2c, &sensors);
}

void loop() {
    uint16_t count = 0;
    bool overflow = false;
    if (LabanSensorsFifoCount(&i2c, &sensors, &count, &overflow) != LABAN_SENSORS_OK) return;
    if (overflow) {
        LabanSensorsResetFifo(&i2c, &sensors);
        LabanLinePrint(&line, LABAN_LINE_WARN, LABAN_TEXT("fifo,MPU6050 FIFO overflowed: samples lost"));
        return;
    }
    if (count < LABAN_SENSORS_PACKET_LENGTH) return;
    uint8_t packet[LABAN_SENSORS_PACKET_LENGTH];
    if (LabanSensorsReadFifo(&i2c, &sensors, packet, 1) != LABAN_SENSORS_OK) return;
    const LabanMpu6050Raw raw = LabanMpu6050ParseBurst(packet);
    int16_t field[3];
    bool fresh = false, valid = false;
    if (sensors.magChip != LABAN_MAG_NONE) {
        LabanSensorsReadMagnetometer(&i2c, &sensors, field, &fresh, &valid);
    }
    LabanLineBegin(&line, LABAN_LINE_RAW);
    LabanLineAppend(&line, LABAN_TEXT(",%U,%d,%d,%d,%d,%d,%d,%d"), sample++, raw.accel[0], raw.accel[1], raw.accel[2],
                    raw.temperature, raw.gyro[0], raw.gyro[1], raw.gyro[2]);
    if (fresh) {
        LabanLineAppend(&line, LABAN_TEXT(",%d,%d,%d"), field[0], field[1], field[2]);
    } else {
        LabanLineAppend(&line, LABAN_TEXT(",,,"));
    }
    LabanLineEnd(&line);
}
