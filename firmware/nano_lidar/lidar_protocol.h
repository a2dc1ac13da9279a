// The 3sd wire protocol and sensor conversions, free of Arduino calls so that the host-side
// tests (test/host_protocol.cpp) compile exactly this code with g++ and compare its bytes with
// the host driver's codec (src/three_sd_lidar/src/three_sd_lidar/protocol.py).
#ifndef NANO_LIDAR_PROTOCOL_H
#define NANO_LIDAR_PROTOCOL_H

#include <stdint.h>

#ifdef __AVR__
#include <util/crc16.h>
#endif

namespace lidar {

const uint8_t REQUEST_SYNC = 0xA5;
const uint8_t REQUEST_READ = 0x52;
const uint8_t RESPONSE_SYNC_0 = 0x5A;
const uint8_t RESPONSE_SYNC_1 = 0xA5;
const uint8_t MAX_ENTRIES = 40;        // the protocol's limit
const uint8_t HEADER_SIZE = 14;
const uint8_t ENTRY_SIZE = 6;

struct Entry {
  uint16_t ir_mm;
  uint16_t us_left_mm;
  uint16_t us_right_mm;
};

// CRC-16/CCITT-FALSE step (poly 0x1021, MSB first); start from 0xFFFF.
inline uint16_t crcUpdate(uint16_t crc, uint8_t byte) {
#ifdef __AVR__
  return _crc_xmodem_update(crc, byte);
#else
  crc ^= (uint16_t)byte << 8;
  for (uint8_t i = 0; i < 8; ++i) crc = (crc & 0x8000) ? (uint16_t)((crc << 1) ^ 0x1021) : (uint16_t)(crc << 1);
  return crc;
#endif
}

inline void putLittle16(uint8_t *out, uint16_t value) {
  out[0] = value & 0xFF;
  out[1] = value >> 8;
}

// Writes one response frame for `n` entries (oldest first, the last taken at `position`) into
// `out`, which must hold HEADER_SIZE + n * ENTRY_SIZE bytes; returns the frame's length.
inline uint16_t encodeFrame(uint8_t *out, const Entry *entries, uint8_t n, uint8_t sweep,
                            uint16_t position, uint16_t max_position, uint16_t step_us,
                            uint16_t age_ms) {
  out[0] = RESPONSE_SYNC_0;
  out[1] = RESPONSE_SYNC_1;
  out[2] = n;
  out[3] = sweep;
  putLittle16(out + 4, position);
  putLittle16(out + 6, max_position);
  putLittle16(out + 8, step_us);
  putLittle16(out + 10, age_ms);
  uint8_t *payload = out + HEADER_SIZE;
  for (uint8_t k = 0; k < n; ++k) {
    putLittle16(payload + k * ENTRY_SIZE, entries[k].ir_mm);
    putLittle16(payload + k * ENTRY_SIZE + 2, entries[k].us_left_mm);
    putLittle16(payload + k * ENTRY_SIZE + 4, entries[k].us_right_mm);
  }
  uint16_t crc = 0xFFFF;
  for (uint8_t i = 2; i < 12; ++i) crc = crcUpdate(crc, out[i]);
  for (uint16_t i = 0; i < (uint16_t)n * ENTRY_SIZE; ++i) crc = crcUpdate(crc, payload[i]);
  putLittle16(out + 12, crc);
  return HEADER_SIZE + (uint16_t)n * ENTRY_SIZE;
}

// Request parser: feed every received byte; true when it completed a request.
struct RequestParser {
  bool have_sync = false;
  bool feed(uint8_t byte) {
    const bool complete = have_sync && byte == REQUEST_READ;
    have_sync = byte == REQUEST_SYNC;
    return complete;
  }
};

// The Sharp equation (thesis eq. 4.2) in millimetres; 0 where it gives no distance: above
// `max_voltage` (the curve folds over) or at or below `offset`.
inline uint16_t sharpMillimetres(float voltage, float slope, float offset, float max_voltage) {
  if (voltage > max_voltage || voltage <= offset) return 0;
  const float mm = 10.0f * slope / (voltage - offset);
  return mm >= 65535.0f ? 65535 : (uint16_t)(mm + 0.5f);
}

// An ultrasonic echo's width [us] as a range [mm]; 0 for no echo or one longer than `max_us`.
inline uint16_t echoMillimetres(unsigned long width_us, unsigned long max_us) {
  const float CM_PER_US = 0.01715f;  // half the speed of sound at 20 degC
  if (width_us == 0 || width_us > max_us) return 0;
  return (uint16_t)(width_us * CM_PER_US * 10.0f + 0.5f);
}

}  // namespace lidar

#endif
