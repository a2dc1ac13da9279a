// Base class of every generated message, and the little-endian field codec the headers use.
// float64 fields are declared double; on AVR a double has 4 bytes, so it is widened to and
// narrowed from the 8-byte IEEE 754 wire format here (denormals become zero, as on the AVR).
#ifndef ROS_MSG_H_
#define ROS_MSG_H_

#include <stdint.h>
#include <string.h>
#include "ros/time.h"

namespace ros
{
  class Msg
  {
    public:
      virtual int serialize(unsigned char *outbuffer) const = 0;
      virtual int deserialize(unsigned char *inbuffer) = 0;
      virtual const char * getType() const = 0;
      virtual const char * getMD5() const = 0;
  };

  template <typename U> inline int put_le(unsigned char *out, U v)
  {
    for (unsigned i = 0; i < sizeof(U); i++) out[i] = (unsigned char)((v >> (8 * i)) & 0xff);
    return sizeof(U);
  }
  template <typename U> inline int get_le(const unsigned char *in, U &v)
  {
    v = 0;
    for (unsigned i = 0; i < sizeof(U); i++) v |= ((U)in[i]) << (8 * i);
    return sizeof(U);
  }

  inline int put(unsigned char *o, uint8_t v) { o[0] = v; return 1; }
  inline int put(unsigned char *o, int8_t v) { o[0] = (uint8_t)v; return 1; }
  inline int put(unsigned char *o, bool v) { o[0] = v ? 1 : 0; return 1; }
  inline int put(unsigned char *o, uint16_t v) { return put_le(o, v); }
  inline int put(unsigned char *o, int16_t v) { return put_le(o, (uint16_t)v); }
  inline int put(unsigned char *o, uint32_t v) { return put_le(o, v); }
  inline int put(unsigned char *o, int32_t v) { return put_le(o, (uint32_t)v); }
  inline int put(unsigned char *o, uint64_t v) { return put_le(o, v); }
  inline int put(unsigned char *o, int64_t v) { return put_le(o, (uint64_t)v); }
  inline int put(unsigned char *o, float v) { uint32_t u; memcpy(&u, &v, 4); return put_le(o, u); }
  inline int put(unsigned char *o, double v)
  {
    if (sizeof(double) == 8) { uint64_t u; memcpy(&u, &v, 8); return put_le(o, u); }
    float f = (float)v;
    uint32_t u; memcpy(&u, &f, 4);
    uint64_t sign = (uint64_t)(u >> 31) << 63;
    uint32_t exp = (u >> 23) & 0xff;
    uint64_t mant = (uint64_t)(u & 0x7fffffUL) << 29;
    uint64_t bits;
    if (exp == 0) bits = sign;                                   // zero (and flushed denormals)
    else if (exp == 0xff) bits = sign | (0x7ffULL << 52) | mant;   // inf, nan
    else bits = sign | ((uint64_t)(exp - 127 + 1023) << 52) | mant;
    return put_le(o, bits);
  }
  inline int put(unsigned char *o, const Time &t) { put_le(o, t.sec); put_le(o + 4, t.nsec); return 8; }
  inline int put(unsigned char *o, const Duration &d) { put(o, d.sec); put(o + 4, d.nsec); return 8; }

  inline int get(const unsigned char *i, uint8_t &v) { v = i[0]; return 1; }
  inline int get(const unsigned char *i, int8_t &v) { v = (int8_t)i[0]; return 1; }
  inline int get(const unsigned char *i, bool &v) { v = i[0] != 0; return 1; }
  inline int get(const unsigned char *i, uint16_t &v) { return get_le(i, v); }
  inline int get(const unsigned char *i, int16_t &v) { uint16_t u; get_le(i, u); v = (int16_t)u; return 2; }
  inline int get(const unsigned char *i, uint32_t &v) { return get_le(i, v); }
  inline int get(const unsigned char *i, int32_t &v) { uint32_t u; get_le(i, u); v = (int32_t)u; return 4; }
  inline int get(const unsigned char *i, uint64_t &v) { return get_le(i, v); }
  inline int get(const unsigned char *i, int64_t &v) { uint64_t u; get_le(i, u); v = (int64_t)u; return 8; }
  inline int get(const unsigned char *i, float &v) { uint32_t u; get_le(i, u); memcpy(&v, &u, 4); return 4; }
  inline int get(const unsigned char *i, double &v)
  {
    uint64_t bits; get_le(i, bits);
    if (sizeof(double) == 8) { memcpy(&v, &bits, 8); return 8; }
    uint32_t sign = (uint32_t)(bits >> 63) << 31;
    int32_t exp = (int32_t)((bits >> 52) & 0x7ff);
    uint32_t mant = (uint32_t)((bits >> 29) & 0x7fffffUL);
    uint32_t u;
    if (exp == 0x7ff) u = sign | (0xffUL << 23) | mant;
    else if (exp - 1023 + 127 >= 0xff) u = sign | (0xffUL << 23);   // too large for a float: inf
    else if (exp - 1023 + 127 <= 0) u = sign;                        // too small: zero
    else u = sign | ((uint32_t)(exp - 1023 + 127) << 23) | mant;
    float f; memcpy(&f, &u, 4); v = f;
    return 8;
  }
  inline int get(const unsigned char *i, Time &t) { get_le(i, t.sec); get_le(i + 4, t.nsec); return 8; }
  inline int get(const unsigned char *i, Duration &d) { get(i, d.sec); get(i + 4, d.nsec); return 8; }

  inline int put_string(unsigned char *o, const char *s)
  {
    uint32_t n = (uint32_t)strlen(s);
    put_le(o, n);
    memcpy(o + 4, s, n);
    return 4 + n;
  }
  // Strings stay in the receive buffer: the text moves one byte back over its length field and
  // gets its terminating NUL where its last byte was.
  inline int get_string(unsigned char *in, const char *&s)
  {
    uint32_t n; get_le(in, n);
    for (uint32_t k = 4; k < 4 + n; k++) in[k - 1] = in[k];
    in[3 + n] = 0;
    s = (const char *)(in + 3);
    return 4 + n;
  }
}

#endif
