// Host build of lidar_protocol.h for the tests: one command per input line, one answer line.
//   frame SWEEP POSITION MAX STEP_US AGE_MS N IR LEFT RIGHT ...  -> the frame's bytes in hex
//   sharp VOLTAGE SLOPE OFFSET MAX_VOLTAGE                       -> millimetres
//   echo WIDTH_US MAX_US                                         -> millimetres
//   requests BYTE ...                                            -> number of complete requests
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "../lidar_protocol.h"

int main() {
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    std::string command;
    in >> command;
    if (command == "frame") {
      unsigned sweep, position, max_position, step_us, age, n;
      in >> sweep >> position >> max_position >> step_us >> age >> n;
      std::vector<lidar::Entry> entries(n);
      for (auto &e : entries) {
        unsigned ir, left, right;
        in >> ir >> left >> right;
        e = {(uint16_t)ir, (uint16_t)left, (uint16_t)right};
      }
      std::vector<uint8_t> out(lidar::HEADER_SIZE + n * lidar::ENTRY_SIZE);
      const uint16_t size = lidar::encodeFrame(out.data(), entries.data(), (uint8_t)n, (uint8_t)sweep,
                                               (uint16_t)position, (uint16_t)max_position,
                                               (uint16_t)step_us, (uint16_t)age);
      for (uint16_t i = 0; i < size; ++i) std::printf("%02x", out[i]);
      std::printf("\n");
    } else if (command == "sharp") {
      float voltage, slope, offset, max_voltage;
      in >> voltage >> slope >> offset >> max_voltage;
      std::printf("%u\n", lidar::sharpMillimetres(voltage, slope, offset, max_voltage));
    } else if (command == "echo") {
      unsigned long width, max_us;
      in >> width >> max_us;
      std::printf("%u\n", lidar::echoMillimetres(width, max_us));
    } else if (command == "requests") {
      lidar::RequestParser parser;
      unsigned byte, count = 0;
      while (in >> byte) count += parser.feed((uint8_t)byte);
      std::printf("%u\n", count);
    }
    std::fflush(stdout);
  }
  return 0;
}
