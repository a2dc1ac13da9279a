// The firmware's ros_lib built on the host, for the tests that run it against the Python bridge.
//   host_device codec-echo TTY   decode frames from TTY and send each one back re-encoded
//   host_device device TTY       a rosserial device: chatter, echo_in -> echo_out, imu,
//                                service mower_state, parameter device_gain logged back,
//                                calls host_mower_state and logs the answer
#include <stdio.h>
#include <string.h>

#include "host/posix_hardware.h"
#include "ros/node_handle.h"
#include "rosshaun_msgs/MowerState.h"
#include "sensor_msgs/Imu.h"
#include "std_msgs/String.h"

typedef ros::NodeHandle_<PosixHardware, 8, 8, 512, 512> NodeHandle;

static int codec_echo()
{
  PosixHardware hw;
  hw.init();
  static uint8_t in[1024], out[1100];
  ros::FrameDecoder decoder(in, sizeof(in));
  unsigned long last = hw.time();
  while (!hw.lost())
  {
    int c = hw.read();
    if (c < 0)
    {
      if (decoder.mid_frame() && hw.time() - last > 200) decoder.expire();
      usleep(200);
      continue;
    }
    last = hw.time();
    if (decoder.push((uint8_t)c))
      hw.write(out, ros::encode_frame(out, decoder.topic_id(), decoder.payload(), decoder.length()));
  }
  return 0;
}

static NodeHandle nh;
static std_msgs::String chatter_msg, echo_msg;
static ros::Publisher chatter("chatter", &chatter_msg);
static ros::Publisher echo_out("echo_out", &echo_msg);
static sensor_msgs::Imu imu_msg;
static ros::Publisher imu("imu", &imu_msg);
static char echo_text[256];

static void on_echo(const std_msgs::String &msg)
{
  snprintf(echo_text, sizeof(echo_text), "echo: %s", msg.data);
  echo_msg.data = echo_text;
  echo_out.publish(&echo_msg);
}
static ros::Subscriber<std_msgs::String> echo_in("echo_in", &on_echo);

static void on_mower_state(const rosshaun_msgs::MowerState::Request &req, rosshaun_msgs::MowerState::Response &res)
{
  res.accepted = req.start;
  res.state = req.mask;
  res.message = "served by C++";
}
static ros::ServiceServer<rosshaun_msgs::MowerState::Request, rosshaun_msgs::MowerState::Response>
    mower_state("mower_state", &on_mower_state);

static ros::ServiceClient<rosshaun_msgs::MowerState::Request, rosshaun_msgs::MowerState::Response>
    host_mower_state("host_mower_state");

static int device()
{
  nh.initNode();
  nh.advertise(chatter);
  nh.advertise(echo_out);
  nh.advertise(imu);
  nh.subscribe(echo_in);
  nh.advertiseService(mower_state);
  nh.serviceClient(host_mower_state);
  static double covariance[9] = {0.5, 0, 0, 0, 0.25, 0, 0, 0, -1.0};
  bool asked = false;
  unsigned long last = 0;
  int count = 0;
  char text[64];
  while (!nh.getHardware()->lost())
  {
    nh.spinOnce();
    if (!nh.connected()) { usleep(500); continue; }
    if (!asked)
    {
      float gain = 0;
      asked = true;
      if (nh.getParam("device_gain", &gain)) snprintf(text, sizeof(text), "gain %.2f", gain);
      else snprintf(text, sizeof(text), "no gain");
      nh.loginfo(text);
      rosshaun_msgs::MowerState::Request request;
      rosshaun_msgs::MowerState::Response response;
      request.mask = 8;
      request.estop = true;
      if (host_mower_state.call(request, response))
        snprintf(text, sizeof(text), "host answered %d %d %s", response.accepted, response.state, response.message);
      else
        snprintf(text, sizeof(text), "host did not answer");
      nh.loginfo(text);
    }
    if (nh.getHardware()->time() - last > 50)
    {
      last = nh.getHardware()->time();
      snprintf(text, sizeof(text), "hello %d", count++);
      chatter_msg.data = text;
      chatter.publish(&chatter_msg);
      imu_msg.header.seq = count;
      imu_msg.header.stamp = nh.now();
      imu_msg.header.frame_id = "imu_link";
      imu_msg.orientation.w = 1.0;
      imu_msg.angular_velocity.z = -0.125;
      for (int i = 0; i < 9; i++) imu_msg.orientation_covariance[i] = covariance[i];
      imu.publish(&imu_msg);
    }
    usleep(500);
  }
  return 0;
}

int main(int argc, char **argv)
{
  if (argc != 3) { fprintf(stderr, "usage: %s codec-echo|device TTY\n", argv[0]); return 2; }
  PosixHardware::port() = argv[2];
  if (strcmp(argv[1], "codec-echo") == 0) return codec_echo();
  if (strcmp(argv[1], "device") == 0) return device();
  fprintf(stderr, "unknown mode %s\n", argv[1]);
  return 2;
}
