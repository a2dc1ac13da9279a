# Raw ranges of the four SRF02 ultrasonic sensors on the front bar, published by the Mega on
# `srf_raw`. The sensors are pinged one after another (they disturb each other) and push their
# result on the bus (auto-feedback); each entry holds the latest result of that sensor.
# The interface node republishes them as sensor_msgs/Range on srf02/<name>.
Header header

# Index of each sensor in the arrays, left to right as seen from behind the robot.
uint8 LEFT_FRONT=0
uint8 LEFT_MIDDLE_FRONT=1
uint8 RIGHT_MIDDLE_FRONT=2
uint8 RIGHT_FRONT=3
uint8 NUM_SENSORS=4

uint16[4] range_cm       # range of each sensor [cm]; 0 = no echo
uint32[4] age_ms         # time since each sensor's range was measured [ms]
