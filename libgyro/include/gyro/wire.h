// gyro/wire.h: the wire protocol between the PC and the gyro firmware, for
// both sides: the command and header bytes, each frame's struct, encoder and
// decoder, and the two CRCs. Freestanding C++11: no standard library beyond
// <stdint.h> and <stddef.h>, no exceptions, no dynamic memory, so the Arduino
// sketch (avr-gcc) includes this very file.
//
//   uint8_t cmd[gyro::wire::kStreamCommandSize];
//   gyro::wire::encode_stream_command(5000, cmd);  // a RateFrame every 5 ms
//   gyro::wire::RateFrame f;
//   if (gyro::wire::decode(in, f)) use(f.raw_z);   // `in`: one whole frame
//
// Every byte, command and rule of the protocol: docs/protocol.md.
#ifndef GYRO_WIRE_H
#define GYRO_WIRE_H

#include <stddef.h>
#include <stdint.h>

namespace gyro {
namespace wire {

// --- bytes PC -> device -------------------------------------------------------

/// The paper's 1-byte request: answered by a PaperFrame.
const uint8_t kRequestPaper = 0x52;  // 'R'
/// Extended request: answered by an ExtendedFrame.
const uint8_t kRequestExtended = 0x58;  // 'X'
/// Identify: answered by an IdentityFrame.
const uint8_t kCommandIdentify = 0x49;  // 'I'
/// Zero the yaw (Yaw = 0 now, keep the bias): 'Z', crc8 (so that a stray
/// 'Z' from line noise or a modem probe's "ATZ" never zeroes a running yaw).
/// Answered by an AckFrame.
const uint8_t kCommandZero = 0x5A;  // 'Z'
/// Size of the whole zero command, CRC included.
const size_t kZeroCommandSize = 2;
/// Recalibrate: 'C', samples u16, interval_us u16, crc8. Answered by an
/// AckFrame at once and a CalibrationFrame when the estimate is done.
const uint8_t kCommandCalibrate = 0x43;  // 'C'
/// Size of the whole recalibrate command, CRC included.
const size_t kCalibrateCommandSize = 6;
/// Rate stream: 'S', interval_us u16, crc8. interval_us in
/// kMinIntervalUs..kMaxIntervalUs starts (or restarts) a stream of raw Z
/// samples, one RateFrame every interval_us; 0 stops it. Answered by an
/// AckFrame.
const uint8_t kCommandStream = 0x53;  // 'S'
/// Size of the whole rate stream command, CRC included.
const size_t kStreamCommandSize = 4;
/// Temperature: answered by a TemperatureFrame (TEMP_OUT now, and as read
/// with the bias of the latest calibration, boot or 'C').
const uint8_t kCommandTemperature = 0x54;  // 'T'
/// IMU stream: 'M', interval_us u16, crc8. Like kCommandStream, but every
/// slot burst-reads all 14 output bytes (ACCEL_XOUT_H..GYRO_ZOUT_L) and
/// sends them in an ImuFrame. One stream runs at a time: 'M' replaces a
/// running 'S' stream and 'S' an 'M' one; interval 0 stops either.
const uint8_t kCommandImuStream = 0x4D;  // 'M'
/// Size of the whole IMU stream command, CRC included.
const size_t kImuStreamCommandSize = 4;
/// Baud: 'B', baud u32, crc8. kBaudDefault or kBaudFast: answered by
/// AckFrame(kStatusOk) at the old baud, then the UART switches. At kBaudFast
/// the device returns to kBaudDefault by itself when no valid command has
/// arrived for kBaudFallbackMs. Any other value: kStatusOutOfRange.
const uint8_t kCommandBaud = 0x42;  // 'B'
/// Size of the whole baud command, CRC included.
const size_t kBaudCommandSize = 6;
/// The UART's speed after reset (the paper's).
const uint32_t kBaudDefault = 115200;
/// The fast speed: exact on the 16 MHz AVR with U2X (UBRR 3), on an FTDI
/// FT232R (3 MHz / 6) and a CH340 (docs/protocol.md, "Baud `B`").
const uint32_t kBaudFast = 500000;
/// At kBaudFast, the time without a valid command after which the device
/// falls back to kBaudDefault (a PC that lost the link finds it there).
const uint16_t kBaudFallbackMs = 3000;
/// The longest command, for the device's receive buffer.
const size_t kMaxCommandSize = 6;

/// Time a command's payload may take to arrive after its first byte; after
/// that the device drops it and answers Status::truncated.
const uint16_t kCommandTimeoutMs = 50;

/// Limits of the recalibrate parameters (inclusive).
const uint16_t kMinSamples = 1;
const uint16_t kMaxSamples = 65535;
const uint16_t kMinIntervalUs = 1000;  // the MPU6050 output rate is 1 kHz at DLPF >= 1
const uint16_t kMaxIntervalUs = 60000;
/// The paper's defaults: N = 10 samples, 5 ms apart.
const uint16_t kDefaultSamples = 10;
const uint16_t kDefaultIntervalUs = 5000;

// --- bytes device -> PC -------------------------------------------------------

/// Header of the paper's 3-byte reply.
const uint8_t kHeaderPaper = 0xA5;
/// Header of the extended reply.
const uint8_t kHeaderExtended = 0xA6;
/// Header of the identify reply.
const uint8_t kHeaderIdentity = 0xA7;
/// Header of the end-of-calibration report.
const uint8_t kHeaderCalibration = 0xA8;
/// Header of a command acknowledgement (or refusal).
const uint8_t kHeaderAck = 0xA9;
/// Header of a raw rate sample of the rate stream.
const uint8_t kHeaderRate = 0xAA;
/// Header of the temperature reply.
const uint8_t kHeaderTemperature = 0xAB;
/// Header of a sample of all channels (the IMU stream).
const uint8_t kHeaderImu = 0xAC;

/// Sizes of the frames, header and CRC included.
const size_t kPaperFrameSize = 3;
const size_t kExtendedFrameSize = 14;
const size_t kIdentityFrameSize = 14;
const size_t kCalibrationFrameSize = 16;
const size_t kAckFrameSize = 5;
const size_t kRateFrameSize = 7;
const size_t kTemperatureFrameSize = 9;
const size_t kImuFrameSize = 19;
/// The largest frame, for buffers.
const size_t kMaxFrameSize = 19;

/// Frame size for a header byte, or 0 when the byte is no known header.
inline size_t frame_size(uint8_t header) {
  switch (header) {
    case kHeaderPaper:
      return kPaperFrameSize;
    case kHeaderExtended:
      return kExtendedFrameSize;
    case kHeaderIdentity:
      return kIdentityFrameSize;
    case kHeaderCalibration:
      return kCalibrationFrameSize;
    case kHeaderAck:
      return kAckFrameSize;
    case kHeaderRate:
      return kRateFrameSize;
    case kHeaderTemperature:
      return kTemperatureFrameSize;
    case kHeaderImu:
      return kImuFrameSize;
    default:
      return 0;
  }
}

/// Answer codes of an AckFrame and of a CalibrationFrame.
enum Status {
  kStatusOk = 0,              ///< done (zero) or accepted (calibrate: started)
  kStatusUnknownCommand = 1,  ///< the command byte is not in this table
  kStatusBadCrc = 2,          ///< the command's CRC-8 did not match
  kStatusTruncated = 3,       ///< the payload did not arrive within kCommandTimeoutMs
  kStatusOutOfRange = 4,      ///< samples, interval or baud outside the limits above
  kStatusBusy = 5,            ///< a calibration is running; try when it reports
  kStatusSensorFault = 6,     ///< the MPU6050 is missing or stopped answering on I2C
};

/// Bits of the flags byte of ExtendedFrame and IdentityFrame.
const uint8_t kFlagCalibrating = 0x01;   ///< a bias estimate is running (yaw held at 0)
const uint8_t kFlagSensorFault = 0x02;   ///< WHO_AM_I wrong or I2C not answering
const uint8_t kFlagYawSaturated = 0x04;  ///< |yaw| exceeded the int32 micro-degree range
const uint8_t kFlagUncalibrated = 0x08;  ///< no bias estimate has completed yet
const uint8_t kFlagStreaming = 0x10;     ///< a rate stream ('S' or 'M') is running
/// The device's last reset was the watchdog's (its loop hung for about 1 s);
/// set from boot until the next reset. Old decoders ignore the bit.
const uint8_t kFlagWatchdogReset = 0x20;

/// Full-scale codes (MPU6050 GYRO_CONFIG FS_SEL) and their sensitivity.
/// 0: +-250 deg/s, 131 LSB/(deg/s); 1: 500, 65.5; 2: 1000, 32.8; 3: 2000, 16.4.
/// Sensitivity x10, as integers: 1310, 655, 328, 164.
/// TEMP_OUT (LSB) in deg C x 100, rounded to nearest: the datasheet's
/// TEMP_OUT / 340 + 36.53 in integers (for tests and displays; the PC
/// computes it in floating point).
inline int32_t temp_centi_c(int16_t temp_raw) {
  const int32_t num = static_cast<int32_t>(temp_raw) * 100 + 1242020;  // 3653 * 340
  return num >= 0 ? (num + 170) / 340 : -((-num + 170) / 340);
}
/// TEMP_OUT value meaning "not read" (no calibration yet, or the read failed):
/// -32768 is -59.8 C, below the part's -40 C.
const int16_t kTempNotRead = -32768;

inline uint16_t sensitivity_x10(uint8_t fs_sel) {
  switch (fs_sel & 3u) {
    case 0:
      return 1310;
    case 1:
      return 655;
    case 2:
      return 328;
    default:
      return 164;
  }
}

// --- byte order ---------------------------------------------------------------

inline void put_u16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFFu);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void put_u32(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFFu);
  p[1] = static_cast<uint8_t>((v >> 8) & 0xFFu);
  p[2] = static_cast<uint8_t>((v >> 16) & 0xFFu);
  p[3] = static_cast<uint8_t>(v >> 24);
}
inline void put_i32(uint8_t* p, int32_t v) { put_u32(p, static_cast<uint32_t>(v)); }
inline void put_i16(uint8_t* p, int16_t v) { put_u16(p, static_cast<uint16_t>(v)); }
inline uint16_t get_u16(const uint8_t* p) {
  return static_cast<uint16_t>(static_cast<uint16_t>(p[0]) |
                               static_cast<uint16_t>(static_cast<uint16_t>(p[1]) << 8));
}
inline uint32_t get_u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
/// Two's complement without implementation-defined conversion.
inline int32_t get_i32(const uint8_t* p) {
  const uint32_t u = get_u32(p);
  return (u & 0x80000000u) ? -static_cast<int32_t>(~u) - 1 : static_cast<int32_t>(u);
}
inline int16_t get_i16(const uint8_t* p) {
  const int32_t u = static_cast<int32_t>(get_u16(p));
  return static_cast<int16_t>(u >= 32768 ? u - 65536L : u);
}

// --- checksums ----------------------------------------------------------------

/// CRC-8 of commands: polynomial 0x07, init 0x00, no reflection, no final XOR
/// (CRC-8/SMBUS; check value of "123456789" is 0xF4).
inline uint8_t crc8(const uint8_t* data, size_t n) {
  uint8_t crc = 0;
  for (size_t i = 0; i < n; ++i) {
    crc = static_cast<uint8_t>(crc ^ data[i]);
    for (int b = 0; b < 8; ++b) {
      crc = (crc & 0x80u) ? static_cast<uint8_t>(static_cast<unsigned>(crc << 1) ^ 0x07u)
                          : static_cast<uint8_t>(crc << 1);
    }
  }
  return crc;
}

/// CRC-16 of replies: CRC-16/CCITT-FALSE, polynomial 0x1021, init 0xFFFF, no
/// reflection, no final XOR (check value of "123456789" is 0x29B1).
inline uint16_t crc16(const uint8_t* data, size_t n) {
  uint16_t crc = 0xFFFFu;
  for (size_t i = 0; i < n; ++i) {
    crc = static_cast<uint16_t>(crc ^ static_cast<uint16_t>(static_cast<uint16_t>(data[i]) << 8));
    for (int b = 0; b < 8; ++b) {
      crc = (crc & 0x8000u) ? static_cast<uint16_t>(static_cast<unsigned>(crc << 1) ^ 0x1021u)
                            : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

// --- binary16 (IEEE 754 half precision) ------------------------------------------
// The firmware's helpers, on 32-bit float bit patterns (the AVR's float and
// double are both binary32). The host's exact double <-> binary16 conversions
// are in gyro/binary16.h.

/// The binary16 bit pattern the device sends for "no yaw yet" (calibrating).
const uint16_t kBinary16QuietNaN = 0x7E00u;

/// binary32 bit pattern -> binary16 bit pattern, rounding to nearest, ties to
/// even; overflow gives +-inf, NaN stays NaN (quiet), subnormals are exact
/// where representable.
inline uint16_t binary16_from_binary32_bits(uint32_t f) {
  const uint16_t sign = static_cast<uint16_t>((f >> 16) & 0x8000u);
  const uint32_t exp = (f >> 23) & 0xFFu;
  uint32_t man = f & 0x7FFFFFu;
  if (exp == 0xFFu) {  // inf or NaN
    return static_cast<uint16_t>(sign | 0x7C00u | (man ? 0x0200u : 0u));
  }
  // Unbiased exponent; binary16 normal range is -14..15.
  const int32_t e = static_cast<int32_t>(exp) - 127;
  if (e > 15) return static_cast<uint16_t>(sign | 0x7C00u);
  if (e >= -14) {
    // Normal: keep 10 bits of mantissa, round the 13 dropped ones.
    uint32_t half = (static_cast<uint32_t>(e + 15) << 10) | (man >> 13);
    const uint32_t rest = man & 0x1FFFu;
    if (rest > 0x1000u || (rest == 0x1000u && (half & 1u))) ++half;  // may carry into inf: correct
    return static_cast<uint16_t>(sign | half);
  }
  if (e < -25) return sign;  // below half of the smallest subnormal: +-0
  // Subnormal: value = man24 * 2^(e-23); unit is 2^-24.
  man |= 0x800000u;                                      // implicit bit
  const uint32_t shift = static_cast<uint32_t>(-e - 1);  // 14..24 dropped bits
  uint32_t half = man >> shift;
  // uint32_t shifts: 1u is 16 bits on the AVR, and shift reaches 24.
  const uint32_t one = 1u;
  const uint32_t rest = man & ((one << shift) - 1u);
  const uint32_t halfway = one << (shift - 1u);
  if (rest > halfway || (rest == halfway && (half & 1u))) ++half;
  return static_cast<uint16_t>(sign | half);
}

/// binary16 bit pattern -> binary32 bit pattern (exact for every pattern).
inline uint32_t binary32_bits_from_binary16(uint16_t h) {
  const uint32_t sign = static_cast<uint32_t>(h & 0x8000u) << 16;
  const uint32_t exp = (h >> 10) & 0x1Fu;
  uint32_t man = h & 0x3FFu;
  if (exp == 0x1Fu) return sign | 0x7F800000u | (man << 13);  // inf / NaN
  if (exp != 0) return sign | ((exp + 112u) << 23) | (man << 13);
  if (man == 0) return sign;  // +-0
  // Subnormal: normalise.
  uint32_t e = 113;
  while ((man & 0x400u) == 0) {
    man <<= 1;
    --e;
  }
  return sign | (e << 23) | ((man & 0x3FFu) << 13);
}

/// float -> binary16 pattern (float is binary32 on the AVR and on the host).
inline uint16_t binary16_from_float(float x) {
  uint32_t bits;
  __builtin_memcpy(&bits, &x, sizeof bits);
  return binary16_from_binary32_bits(bits);
}
/// binary16 pattern -> float, exact.
inline float float_from_binary16(uint16_t h) {
  const uint32_t bits = binary32_bits_from_binary16(h);
  float x;
  __builtin_memcpy(&x, &bits, sizeof x);
  return x;
}

// --- frames -------------------------------------------------------------------
// Each frame is a plain struct (its fields in host units) plus an encoder that
// writes the exact bytes and a decoder that checks header and CRC. Byte
// offsets are given in the comments; docs/protocol.md has the same tables.

/// Paper frame: [0] 0xA5, [1..2] yaw binary16 LE (degrees). No CRC (the
/// paper's format).
struct PaperFrame {
  uint16_t yaw_binary16;  ///< binary16 bit pattern of the yaw in degrees
};

/// Extended frame: [0] 0xA6, [1..2] seq u16, [3..6] t_us u32 (device
/// micros(), wraps), [7..10] yaw_udeg i32 (micro-degrees, saturating),
/// [11] flags, [12..13] CRC-16 of [0..11].
struct ExtendedFrame {
  uint16_t seq;      ///< counts extended replies, wraps at 65536
  uint32_t t_us;     ///< device time of the last integration step, us (wraps)
  int32_t yaw_udeg;  ///< yaw in micro-degrees (1e-6 deg)
  uint8_t flags;     ///< kFlag* bits
};

/// Identity frame: [0] 0xA7, [1] fw major, [2] fw minor, [3] fw patch,
/// [4..5] samples u16 (N of the current bias), [6..7] interval_us u16,
/// [8] fs_sel (0..3), [9] dlpf_cfg (0..6), [10] who_am_i (read at start;
/// 0x68 for an MPU6050), [11] flags, [12..13] CRC-16 of [0..11].
struct IdentityFrame {
  uint8_t fw_major;
  uint8_t fw_minor;
  uint8_t fw_patch;
  uint16_t samples;
  uint16_t interval_us;
  uint8_t fs_sel;
  uint8_t dlpf_cfg;
  uint8_t who_am_i;
  uint8_t flags;
};

/// Calibration frame (sent when a bias estimate ends): [0] 0xA8, [1] status
/// (kStatusOk or kStatusSensorFault), [2..3] samples u16, [4..5] interval_us
/// u16, [6..9] bias_sum i32 (sum of the N raw Z samples, LSB; bias =
/// bias_sum / samples), [10..13] spread_mlsb u32 (sample standard deviation
/// of the N samples, n-1, in milli-LSB; 0 when N = 1), [14..15] CRC-16 of
/// [0..13].
struct CalibrationFrame {
  uint8_t status;
  uint16_t samples;
  uint16_t interval_us;
  int32_t bias_sum;
  uint32_t spread_mlsb;
};

/// Ack frame: [0] 0xA9, [1] the command byte answered, [2] status,
/// [3..4] CRC-16 of [0..2].
struct AckFrame {
  uint8_t command;
  uint8_t status;
};

/// Rate frame (the rate stream, one per slot): [0] 0xAA, [1..2] seq u16
/// (the slot's number since the stream started, wraps at 65536: a slot the
/// device could not sample in time is skipped, so a gap in seq is a gap in
/// time; slot k is sampled k+1 intervals after the 'S' command),
/// [3..4] raw_z i16 (GYRO_ZOUT in LSB, no bias removed; deg/s = raw_z /
/// sensitivity of the fs_sel in the IdentityFrame), [5..6] CRC-16 of [0..4].
struct RateFrame {
  uint16_t seq;   ///< slot number since the stream started (wraps)
  int16_t raw_z;  ///< raw Z rate, LSB
};

/// Temperature frame (answers 'T'): [0] 0xAB, [1..2] cal_temp_raw i16
/// (TEMP_OUT read with the last bias sample of the latest completed
/// calibration, boot or 'C'; kTempNotRead before one completed), [3..4]
/// temp_raw i16 (TEMP_OUT read for this reply; kTempNotRead when the read
/// failed), [5] calibrations u8 (completed since reset, the boot one
/// included; wraps), [6] flags, [7..8] CRC-16 of [0..6].
/// deg C = raw / 340 + 36.53.
struct TemperatureFrame {
  int16_t cal_temp_raw;  ///< TEMP_OUT at the latest calibration, LSB
  int16_t temp_raw;      ///< TEMP_OUT now, LSB
  uint8_t calibrations;  ///< calibrations completed since reset
  uint8_t flags;         ///< kFlag* bits
};

/// IMU frame (the IMU stream, one per slot): [0] 0xAC, [1..2] seq u16 (as
/// in RateFrame), then the 14 output registers in their order, each i16 LE:
/// [3..4] accel_x, [5..6] accel_y, [7..8] accel_z (ACCEL_*OUT, LSB; 16384
/// per g at AFS_SEL 0), [9..10] temp (TEMP_OUT), [11..12] gyro_x,
/// [13..14] gyro_y, [15..16] gyro_z (GYRO_*OUT, LSB), [17..18] CRC-16 of
/// [0..16]. All read in one burst: one sample of the sensor.
struct ImuFrame {
  uint16_t seq;      ///< slot number since the stream started (wraps)
  int16_t accel[3];  ///< ACCEL_XOUT, ACCEL_YOUT, ACCEL_ZOUT, LSB
  int16_t temp_raw;  ///< TEMP_OUT, LSB
  int16_t gyro[3];   ///< GYRO_XOUT, GYRO_YOUT, GYRO_ZOUT, LSB
};

inline void encode(const PaperFrame& f, uint8_t* out) {
  out[0] = kHeaderPaper;
  put_u16(out + 1, f.yaw_binary16);
}
inline void encode(const ExtendedFrame& f, uint8_t* out) {
  out[0] = kHeaderExtended;
  put_u16(out + 1, f.seq);
  put_u32(out + 3, f.t_us);
  put_i32(out + 7, f.yaw_udeg);
  out[11] = f.flags;
  put_u16(out + 12, crc16(out, 12));
}
inline void encode(const IdentityFrame& f, uint8_t* out) {
  out[0] = kHeaderIdentity;
  out[1] = f.fw_major;
  out[2] = f.fw_minor;
  out[3] = f.fw_patch;
  put_u16(out + 4, f.samples);
  put_u16(out + 6, f.interval_us);
  out[8] = f.fs_sel;
  out[9] = f.dlpf_cfg;
  out[10] = f.who_am_i;
  out[11] = f.flags;
  put_u16(out + 12, crc16(out, 12));
}
inline void encode(const CalibrationFrame& f, uint8_t* out) {
  out[0] = kHeaderCalibration;
  out[1] = f.status;
  put_u16(out + 2, f.samples);
  put_u16(out + 4, f.interval_us);
  put_i32(out + 6, f.bias_sum);
  put_u32(out + 10, f.spread_mlsb);
  put_u16(out + 14, crc16(out, 14));
}
inline void encode(const AckFrame& f, uint8_t* out) {
  out[0] = kHeaderAck;
  out[1] = f.command;
  out[2] = f.status;
  put_u16(out + 3, crc16(out, 3));
}
inline void encode(const RateFrame& f, uint8_t* out) {
  out[0] = kHeaderRate;
  put_u16(out + 1, f.seq);
  put_i16(out + 3, f.raw_z);
  put_u16(out + 5, crc16(out, 5));
}

inline void encode(const TemperatureFrame& f, uint8_t* out) {
  out[0] = kHeaderTemperature;
  put_i16(out + 1, f.cal_temp_raw);
  put_i16(out + 3, f.temp_raw);
  out[5] = f.calibrations;
  out[6] = f.flags;
  put_u16(out + 7, crc16(out, 7));
}
inline void encode(const ImuFrame& f, uint8_t* out) {
  out[0] = kHeaderImu;
  put_u16(out + 1, f.seq);
  for (int i = 0; i < 3; ++i) put_i16(out + 3 + 2 * i, f.accel[i]);
  put_i16(out + 9, f.temp_raw);
  for (int i = 0; i < 3; ++i) put_i16(out + 11 + 2 * i, f.gyro[i]);
  put_u16(out + 17, crc16(out, 17));
}

/// True when `in` (frame_size(in[0]) bytes) ends in the right CRC-16.
/// Paper frames carry no CRC and always pass.
inline bool crc_ok(const uint8_t* in) {
  const size_t n = frame_size(in[0]);
  if (n == 0) return false;
  if (in[0] == kHeaderPaper) return true;
  return get_u16(in + n - 2) == crc16(in, n - 2);
}

/// Decoders: `in` holds a whole frame of the right header; they return false
/// (and leave `f` alone) on a wrong header or CRC.
inline bool decode(const uint8_t* in, PaperFrame& f) {
  if (in[0] != kHeaderPaper) return false;
  f.yaw_binary16 = get_u16(in + 1);
  return true;
}
inline bool decode(const uint8_t* in, ExtendedFrame& f) {
  if (in[0] != kHeaderExtended || !crc_ok(in)) return false;
  f.seq = get_u16(in + 1);
  f.t_us = get_u32(in + 3);
  f.yaw_udeg = get_i32(in + 7);
  f.flags = in[11];
  return true;
}
inline bool decode(const uint8_t* in, IdentityFrame& f) {
  if (in[0] != kHeaderIdentity || !crc_ok(in)) return false;
  f.fw_major = in[1];
  f.fw_minor = in[2];
  f.fw_patch = in[3];
  f.samples = get_u16(in + 4);
  f.interval_us = get_u16(in + 6);
  f.fs_sel = in[8];
  f.dlpf_cfg = in[9];
  f.who_am_i = in[10];
  f.flags = in[11];
  return true;
}
inline bool decode(const uint8_t* in, CalibrationFrame& f) {
  if (in[0] != kHeaderCalibration || !crc_ok(in)) return false;
  f.status = in[1];
  f.samples = get_u16(in + 2);
  f.interval_us = get_u16(in + 4);
  f.bias_sum = get_i32(in + 6);
  f.spread_mlsb = get_u32(in + 10);
  return true;
}
inline bool decode(const uint8_t* in, AckFrame& f) {
  if (in[0] != kHeaderAck || !crc_ok(in)) return false;
  f.command = in[1];
  f.status = in[2];
  return true;
}
inline bool decode(const uint8_t* in, RateFrame& f) {
  if (in[0] != kHeaderRate || !crc_ok(in)) return false;
  f.seq = get_u16(in + 1);
  f.raw_z = get_i16(in + 3);
  return true;
}

inline bool decode(const uint8_t* in, TemperatureFrame& f) {
  if (in[0] != kHeaderTemperature || !crc_ok(in)) return false;
  f.cal_temp_raw = get_i16(in + 1);
  f.temp_raw = get_i16(in + 3);
  f.calibrations = in[5];
  f.flags = in[6];
  return true;
}
inline bool decode(const uint8_t* in, ImuFrame& f) {
  if (in[0] != kHeaderImu || !crc_ok(in)) return false;
  f.seq = get_u16(in + 1);
  for (int i = 0; i < 3; ++i) f.accel[i] = get_i16(in + 3 + 2 * i);
  f.temp_raw = get_i16(in + 9);
  for (int i = 0; i < 3; ++i) f.gyro[i] = get_i16(in + 11 + 2 * i);
  return true;
}

/// Writes the recalibrate command (kCalibrateCommandSize bytes) into `out`.
inline void encode_calibrate_command(uint16_t samples, uint16_t interval_us, uint8_t* out) {
  out[0] = kCommandCalibrate;
  put_u16(out + 1, samples);
  put_u16(out + 3, interval_us);
  out[5] = crc8(out, 5);
}

/// Writes the zero command (kZeroCommandSize bytes) into `out`.
inline void encode_zero_command(uint8_t* out) {
  out[0] = kCommandZero;
  out[1] = crc8(out, 1);
}

/// Writes the rate stream command (kStreamCommandSize bytes) into `out`;
/// interval_us 0 stops the stream.
inline void encode_stream_command(uint16_t interval_us, uint8_t* out) {
  out[0] = kCommandStream;
  put_u16(out + 1, interval_us);
  out[3] = crc8(out, 3);
}

/// Writes the IMU stream command (kImuStreamCommandSize bytes) into `out`;
/// interval_us 0 stops the stream.
inline void encode_imu_stream_command(uint16_t interval_us, uint8_t* out) {
  out[0] = kCommandImuStream;
  put_u16(out + 1, interval_us);
  out[3] = crc8(out, 3);
}

/// Writes the baud command (kBaudCommandSize bytes) into `out`.
inline void encode_baud_command(uint32_t baud, uint8_t* out) {
  out[0] = kCommandBaud;
  put_u32(out + 1, baud);
  out[5] = crc8(out, 5);
}

/// Size of a command for its first byte (1 for the single-byte ones), or 0
/// for a byte that is no command.
inline size_t command_size(uint8_t first) {
  switch (first) {
    case kRequestPaper:
    case kRequestExtended:
    case kCommandIdentify:
    case kCommandTemperature:
      return 1;
    case kCommandZero:
      return kZeroCommandSize;
    case kCommandCalibrate:
      return kCalibrateCommandSize;
    case kCommandStream:
      return kStreamCommandSize;
    case kCommandImuStream:
      return kImuStreamCommandSize;
    case kCommandBaud:
      return kBaudCommandSize;
    default:
      return 0;
  }
}

}  // namespace wire
}  // namespace gyro

#endif  // GYRO_WIRE_H
