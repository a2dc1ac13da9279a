# Step counts of the two stepper motors, published by the Mega on `stepper_feedback` at about
# 20 Hz. The counts are the robot's only odometry (no encoders): the ISR counts every microstep
# up or down by direction. Counters are cumulative and wrap at the int32 range.
Header header
int32 left_steps         # cumulative microsteps of the left wheel, positive = forward
int32 right_steps        # cumulative microsteps of the right wheel, positive = forward
float32 left             # left wheel angular velocity currently commanded [rad/s]
float32 right            # right wheel angular velocity currently commanded [rad/s]
