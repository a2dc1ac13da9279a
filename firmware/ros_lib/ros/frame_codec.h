// rosserial frame codec, protocol version 2 (hydro and later):
//   0xff 0xfe | len lo, hi | 255 - (len lo + hi) % 256 | topic lo, hi | payload | 255 - (topic + payload) % 256
// The decoder takes one byte at a time (for a UART) into a caller's buffer and counts what it drops.
#ifndef ROS_FRAME_CODEC_H_
#define ROS_FRAME_CODEC_H_

#include <stdint.h>
#include <string.h>

namespace ros
{
  const uint8_t SYNC_FLAG = 0xff;
  const uint8_t PROTOCOL_VERSION = 0xfe;
  const int FRAME_HEADER = 7;
  const int FRAME_OVERHEAD = 8;

  // Writes the header into out[0..6] and the checksum after out[7..7+length); the payload must
  // already be at out + 7. Returns the frame length.
  inline int frame_in_place(uint8_t *out, uint16_t topic_id, uint16_t length)
  {
    out[0] = SYNC_FLAG;
    out[1] = PROTOCOL_VERSION;
    out[2] = (uint8_t)(length & 0xff);
    out[3] = (uint8_t)(length >> 8);
    out[4] = 255 - (uint8_t)((out[2] + out[3]) % 256);
    out[5] = (uint8_t)(topic_id & 0xff);
    out[6] = (uint8_t)(topic_id >> 8);
    unsigned sum = out[5] + out[6];
    for (uint16_t i = 0; i < length; i++) sum += out[FRAME_HEADER + i];
    out[FRAME_HEADER + length] = 255 - (uint8_t)(sum % 256);
    return length + FRAME_OVERHEAD;
  }

  inline int encode_frame(uint8_t *out, uint16_t topic_id, const uint8_t *payload, uint16_t length)
  {
    memmove(out + FRAME_HEADER, payload, length);
    return frame_in_place(out, topic_id, length);
  }

  struct FrameStats
  {
    uint32_t frames, bad_version, bad_length_checksum, bad_checksum, oversize, truncated;
  };

  class FrameDecoder
  {
    public:
      FrameDecoder(uint8_t *buffer, uint16_t capacity) : buffer_(buffer), capacity_(capacity) { memset(&stats, 0, sizeof(stats)); reset(); }

      // Feeds one byte; true when it completed a good frame (then topic_id(), payload(), length()).
      bool push(uint8_t c)
      {
        switch (state_)
        {
          case SYNC: if (c == SYNC_FLAG) state_ = VERSION; return false;
          case VERSION:
            if (c == PROTOCOL_VERSION) state_ = LEN_LO;
            else if (c != SYNC_FLAG) { stats.bad_version++; state_ = SYNC; }
            return false;
          case LEN_LO: length_ = c; len_sum_ = c; state_ = LEN_HI; return false;
          case LEN_HI: length_ |= (uint16_t)c << 8; len_sum_ += c; state_ = LEN_CHK; return false;
          case LEN_CHK:
            if ((len_sum_ + c) % 256 != 255) { stats.bad_length_checksum++; state_ = SYNC; }
            else if (length_ > capacity_) { stats.oversize++; state_ = SYNC; }
            else state_ = TOPIC_LO;
            return false;
          case TOPIC_LO: topic_ = c; sum_ = c; state_ = TOPIC_HI; return false;
          case TOPIC_HI:
            topic_ |= (uint16_t)c << 8; sum_ += c; index_ = 0;
            state_ = length_ ? PAYLOAD : CHECKSUM;
            return false;
          case PAYLOAD:
            buffer_[index_++] = c; sum_ += c;
            if (index_ == length_) state_ = CHECKSUM;
            return false;
          case CHECKSUM:
            state_ = SYNC;
            if ((sum_ + c) % 256 != 255) { stats.bad_checksum++; return false; }
            stats.frames++;
            return true;
        }
        return false;
      }

      // The line went quiet in the middle of a frame: drop it.
      void expire() { if (state_ != SYNC) { stats.truncated++; state_ = SYNC; } }
      void reset() { state_ = SYNC; }
      bool mid_frame() const { return state_ != SYNC; }
      uint16_t topic_id() const { return topic_; }
      uint16_t length() const { return length_; }
      uint8_t *payload() { return buffer_; }

      FrameStats stats;

    private:
      enum State { SYNC, VERSION, LEN_LO, LEN_HI, LEN_CHK, TOPIC_LO, TOPIC_HI, PAYLOAD, CHECKSUM };
      uint8_t *buffer_;
      uint16_t capacity_;
      State state_;
      uint16_t length_, topic_, index_;
      unsigned len_sum_, sum_;
  };
}

#endif
