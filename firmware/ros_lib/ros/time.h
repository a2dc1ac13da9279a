// ROS time and duration as the wire carries them (two 32-bit fields each).
#ifndef ROS_TIME_H_
#define ROS_TIME_H_

#include <stdint.h>

namespace ros
{
  class Duration
  {
    public:
      int32_t sec, nsec;
      Duration() : sec(0), nsec(0) {}
      Duration(int32_t s, int32_t n) : sec(s), nsec(n) {}
      double toSec() const { return (double)sec + 1e-9 * (double)nsec; }
  };

  class Time
  {
    public:
      uint32_t sec, nsec;
      Time() : sec(0), nsec(0) {}
      Time(uint32_t s, uint32_t n) : sec(s), nsec(n) {}
      double toSec() const { return (double)sec + 1e-9 * (double)nsec; }
      // Adds milliseconds, carrying nanoseconds into seconds.
      Time plusMillis(uint32_t ms) const
      {
        uint32_t s = sec + ms / 1000UL;
        uint32_t n = nsec + (ms % 1000UL) * 1000000UL;
        if (n >= 1000000000UL) { s += 1; n -= 1000000000UL; }
        return Time(s, n);
      }
  };
}

#endif
