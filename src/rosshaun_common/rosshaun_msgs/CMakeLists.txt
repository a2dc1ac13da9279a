cmake_minimum_required(VERSION 3.0.2)
project(rosshaun_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)

add_message_files(FILES
  ChangeState.msg
  ControllerState.msg
  Launch.msg
  SrfRaw.msg
  Status.msg
  StepperFeedback.msg
  StepperSetpoint.msg
)
add_service_files(FILES
  MowerState.srv
)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs)
