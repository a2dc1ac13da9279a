// The NodeHandle's hardware on a POSIX host: a tty (e.g. a pty slave) in raw mode, the monotonic
// clock in milliseconds. For building the firmware's ros_lib on the host in tests.
#ifndef ROS_POSIX_HARDWARE_H_
#define ROS_POSIX_HARDWARE_H_

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

class PosixHardware
{
  public:
    PosixHardware() : fd_(-1), lost_(false) {}
    static const char *&port() { static const char *path = 0; return path; }

    void init()
    {
      fd_ = open(port(), O_RDWR | O_NOCTTY | O_NONBLOCK);
      if (fd_ < 0) { lost_ = true; return; }
      termios tio;
      if (tcgetattr(fd_, &tio) == 0) { cfmakeraw(&tio); tcsetattr(fd_, TCSANOW, &tio); }
    }

    int read()
    {
      if (fd_ < 0) return -1;
      unsigned char c;
      ssize_t n = ::read(fd_, &c, 1);
      if (n == 1) return c;
      if (n == 0 || (errno != EAGAIN && errno != EINTR)) lost_ = true;  // EIO: the other end closed
      return -1;
    }

    void write(const uint8_t *data, int length)
    {
      while (length > 0 && fd_ >= 0)
      {
        ssize_t n = ::write(fd_, data, length);
        if (n < 0) { if (errno == EAGAIN || errno == EINTR) continue; lost_ = true; return; }
        data += n;
        length -= (int)n;
      }
    }

    unsigned long time()
    {
      timespec ts;
      clock_gettime(CLOCK_MONOTONIC, &ts);
      return (unsigned long)ts.tv_sec * 1000UL + (unsigned long)(ts.tv_nsec / 1000000L);
    }

    bool lost() const { return lost_; }
    int fd() const { return fd_; }

  private:
    int fd_;
    bool lost_;
};

#endif
