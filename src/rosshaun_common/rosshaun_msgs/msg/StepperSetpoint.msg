# Wheel speed setpoints for the two stepper motors, published by the interface node on
# `stepper_setpoint` and executed by the Mega with the period p = 2 pi 10^6 / (omega S M delta) us.
# REP 103: positive speed drives the robot forward on both wheels.
Header header
float32 left             # left wheel angular velocity [rad/s]
float32 right            # right wheel angular velocity [rad/s]
