# The seven states of the Arduino Mega controller's state machine (thesis fig. 4.10) and the
# mowing-mode codes shared by Status, MowerState and the interface node. Constants only: other
# messages carry a `uint8 state` field that takes one of these values.
#
# Motors are driven only in RUN and MOW; the blade relay may only be closed in MOW.
uint8 INIT=0      # power-up, waiting for the first time sync with the host
uint8 IDLE=1      # linked to ROS, motors off, waiting for `start`
uint8 RUN=2       # driving on stepper setpoints, blade off
uint8 MOW=3       # driving on stepper setpoints, blade on
uint8 BLOCKED=4   # bumper closed: blade off, only the inverse of the last step command is accepted
uint8 ERROR=5     # e-stop: everything off; left only by `reset` while the e-switch is released
uint8 SLEEP=6     # link to the ROS master lost: everything off until the link is back
uint8 NUM_STATES=7
