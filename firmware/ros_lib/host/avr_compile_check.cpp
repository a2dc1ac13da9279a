// Compiled for the ATmega2560 by the tests: the ros_lib, its generated headers and an Arduino sketch's
// use of them (publisher, subscriber, service, parameter) build with avr-g++ as the firmware will.
#include <ros.h>
#include <std_msgs/String.h>
#include <sensor_msgs/Imu.h>
#include <rosshaun_msgs/MowerState.h>
#include <rosshaun_msgs/StepperSetpoint.h>
ros::NodeHandle nh;
std_msgs::String text;
ros::Publisher chatter("chatter", &text);
sensor_msgs::Imu imu;
ros::Publisher imu_pub("imu", &imu);
void on_setpoint(const rosshaun_msgs::StepperSetpoint &sp) { (void)sp; }
ros::Subscriber<rosshaun_msgs::StepperSetpoint> sub("stepper_setpoint", &on_setpoint);
void serve(const rosshaun_msgs::MowerState::Request &req, rosshaun_msgs::MowerState::Response &res) { res.accepted = req.start; }
ros::ServiceServer<rosshaun_msgs::MowerState::Request, rosshaun_msgs::MowerState::Response> srv("mower_state", &serve);
void setup() { nh.initNode(); nh.advertise(chatter); nh.advertise(imu_pub); nh.subscribe(sub); nh.advertiseService(srv); }
void loop() { text.data = "hi"; chatter.publish(&text); imu.orientation.w = 1.0; imu_pub.publish(&imu); float g; nh.getParam("g", &g); nh.spinOnce(); }
