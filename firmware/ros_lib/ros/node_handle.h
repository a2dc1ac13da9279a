// The device side of rosserial (protocol version 2): endpoints, topic negotiation, time sync,
// parameters, logging. Wire-compatible with rosserial_python and with our serial_node.
//
//   ros::NodeHandle nh;               // NodeHandle_<ArduinoHardware> (see ros.h)
//   std_msgs::String text;
//   ros::Publisher chatter("chatter", &text);
//   void on_cmd(const geometry_msgs::Twist &cmd) { ... }
//   ros::Subscriber<geometry_msgs::Twist> cmd_sub("cmd_vel", &on_cmd);
//   setup(): nh.initNode(); nh.advertise(chatter); nh.subscribe(cmd_sub);
//   loop():  chatter.publish(&text); nh.spinOnce();
#ifndef ROS_NODE_HANDLE_H_
#define ROS_NODE_HANDLE_H_

#include <stdint.h>
#include <string.h>

#include "ros/frame_codec.h"
#include "ros/msg.h"
#include "ros/time.h"
#include "rosserial_msgs/Log.h"
#include "rosserial_msgs/RequestParam.h"
#include "rosserial_msgs/TopicInfo.h"

namespace ros
{
  const uint16_t FIRST_USER_TOPIC_ID = 100;
  const unsigned long SYNC_INTERVAL_MS = 2500;     // time requests while connected
  const unsigned long SYNC_LOST_MS = 11000;        // no time answer for this long: host gone
  const unsigned long FRAME_TIMEOUT_MS = 20;       // silence mid-frame: drop the partial frame
  const int SPIN_OK = 0, SPIN_ERR = -1, SPIN_TIMEOUT = -2;

  class NodeHandleBase_
  {
    public:
      virtual int publish(uint16_t id, const Msg *msg) = 0;
      virtual int spinOnce() = 0;
      virtual bool connected() = 0;
  };

  class Publisher
  {
    public:
      Publisher(const char *topic_name, Msg *msg, int endpoint = rosserial_msgs::TopicInfo::ID_PUBLISHER)
        : topic_(topic_name), msg_(msg), id_(0), nh_(0), endpoint_(endpoint) {}
      int publish(const Msg *msg) { return nh_ ? nh_->publish(id_, msg) : SPIN_ERR; }
      int getEndpointType() const { return endpoint_; }

      const char *topic_;
      Msg *msg_;
      uint16_t id_;
      NodeHandleBase_ *nh_;

    private:
      int endpoint_;
  };

  class Subscriber_
  {
    public:
      virtual void callback(unsigned char *data) = 0;
      virtual int getEndpointType() = 0;
      virtual const char *getMsgType() = 0;
      virtual const char *getMsgMD5() = 0;
      uint16_t id_;
      const char *topic_;
  };

  template <typename MsgT, typename ObjT = void>
  class Subscriber : public Subscriber_
  {
    public:
      typedef void (ObjT::*CallbackT)(const MsgT &);
      Subscriber(const char *topic_name, CallbackT cb, ObjT *obj,
                 int endpoint = rosserial_msgs::TopicInfo::ID_SUBSCRIBER)
        : cb_(cb), obj_(obj), endpoint_(endpoint) { topic_ = topic_name; }
      virtual void callback(unsigned char *data) { msg.deserialize(data); (obj_->*cb_)(msg); }
      virtual int getEndpointType() { return endpoint_; }
      virtual const char *getMsgType() { return msg.getType(); }
      virtual const char *getMsgMD5() { return msg.getMD5(); }
      MsgT msg;

    private:
      CallbackT cb_;
      ObjT *obj_;
      int endpoint_;
  };

  template <typename MsgT>
  class Subscriber<MsgT, void> : public Subscriber_
  {
    public:
      typedef void (*CallbackT)(const MsgT &);
      Subscriber(const char *topic_name, CallbackT cb, int endpoint = rosserial_msgs::TopicInfo::ID_SUBSCRIBER)
        : cb_(cb), endpoint_(endpoint) { topic_ = topic_name; }
      virtual void callback(unsigned char *data) { msg.deserialize(data); cb_(msg); }
      virtual int getEndpointType() { return endpoint_; }
      virtual const char *getMsgType() { return msg.getType(); }
      virtual const char *getMsgMD5() { return msg.getMD5(); }
      MsgT msg;

    private:
      CallbackT cb_;
      int endpoint_;
  };

  // A service the device serves: requests come in on the subscriber, responses go out on pub.
  template <typename MReq, typename MRes>
  class ServiceServer : public Subscriber_
  {
    public:
      typedef void (*CallbackT)(const MReq &, MRes &);
      ServiceServer(const char *name, CallbackT cb)
        : pub(name, &resp, rosserial_msgs::TopicInfo::ID_SERVICE_SERVER + rosserial_msgs::TopicInfo::ID_PUBLISHER), cb_(cb)
      { topic_ = name; }
      virtual void callback(unsigned char *data) { req.deserialize(data); cb_(req, resp); pub.publish(&resp); }
      virtual int getEndpointType()
      { return rosserial_msgs::TopicInfo::ID_SERVICE_SERVER + rosserial_msgs::TopicInfo::ID_SUBSCRIBER; }
      virtual const char *getMsgType() { return req.getType(); }
      virtual const char *getMsgMD5() { return req.getMD5(); }
      MReq req;
      MRes resp;
      Publisher pub;

    private:
      CallbackT cb_;
  };

  // A ROS service the device calls: requests go out on pub, the response comes in here.
  template <typename MReq, typename MRes>
  class ServiceClient : public Subscriber_
  {
    public:
      explicit ServiceClient(const char *name)
        : pub(name, &req, rosserial_msgs::TopicInfo::ID_SERVICE_CLIENT + rosserial_msgs::TopicInfo::ID_PUBLISHER),
          waiting_(false), ret_(0) { topic_ = name; }
      // Blocks (spinning the node handle) until the response arrives; false when not connected or
      // after spins_allowed spins without an answer.
      bool call(const MReq &request, MRes &response, unsigned long spins_allowed = 100000UL)
      {
        if (!pub.nh_ || !pub.nh_->connected()) return false;
        ret_ = &response;
        waiting_ = true;
        if (pub.publish(&request) < 0) { waiting_ = false; return false; }
        while (waiting_ && spins_allowed-- > 0) pub.nh_->spinOnce();
        bool answered = !waiting_;
        waiting_ = false;
        return answered;
      }
      virtual void callback(unsigned char *data) { if (waiting_) { ret_->deserialize(data); waiting_ = false; } }
      virtual int getEndpointType()
      { return rosserial_msgs::TopicInfo::ID_SERVICE_CLIENT + rosserial_msgs::TopicInfo::ID_SUBSCRIBER; }
      virtual const char *getMsgType() { return resp.getType(); }
      virtual const char *getMsgMD5() { return resp.getMD5(); }
      MReq req;
      MRes resp;
      Publisher pub;

    private:
      bool waiting_;
      MRes *ret_;
  };

  template <class Hardware, int MAX_SUBSCRIBERS = 25, int MAX_PUBLISHERS = 25,
            int INPUT_SIZE = 512, int OUTPUT_SIZE = 512>
  class NodeHandle_ : public NodeHandleBase_
  {
    public:
      NodeHandle_() : decoder_(message_in_, INPUT_SIZE), configured_(false), param_received_(false),
                      sec_offset_(0), nsec_offset_(0), rt_time_(0), last_sync_time_(0),
                      last_sync_receive_time_(0), last_byte_time_(0)
      {
        memset(publishers_, 0, sizeof(publishers_));
        memset(subscribers_, 0, sizeof(subscribers_));
      }

      Hardware *getHardware() { return &hardware_; }
      void initNode() { hardware_.init(); configured_ = false; decoder_.reset(); }
      virtual bool connected() { return configured_; }
      const FrameStats &frameStats() const { return decoder_.stats; }

      bool advertise(Publisher &p)
      {
        for (int i = 0; i < MAX_PUBLISHERS; i++)
          if (publishers_[i] == 0)
          {
            publishers_[i] = &p;
            p.id_ = FIRST_USER_TOPIC_ID + MAX_SUBSCRIBERS + i;
            p.nh_ = this;
            return true;
          }
        return false;
      }

      bool subscribe(Subscriber_ &s)
      {
        for (int i = 0; i < MAX_SUBSCRIBERS; i++)
          if (subscribers_[i] == 0)
          {
            subscribers_[i] = &s;
            s.id_ = FIRST_USER_TOPIC_ID + i;
            return true;
          }
        return false;
      }

      template <typename MReq, typename MRes> bool advertiseService(ServiceServer<MReq, MRes> &srv)
      { return advertise(srv.pub) && subscribe(srv); }

      template <typename MReq, typename MRes> bool serviceClient(ServiceClient<MReq, MRes> &srv)
      { return advertise(srv.pub) && subscribe(srv); }

      virtual int spinOnce()
      {
        unsigned long now = hardware_.time();
        if (configured_ && now - last_sync_receive_time_ > SYNC_LOST_MS) configured_ = false;
        if (decoder_.mid_frame() && now - last_byte_time_ > FRAME_TIMEOUT_MS) decoder_.expire();
        int result = SPIN_OK;
        for (int budget = INPUT_SIZE + FRAME_OVERHEAD; budget > 0; budget--)
        {
          int c = hardware_.read();
          if (c < 0) break;
          last_byte_time_ = hardware_.time();
          if (decoder_.push((uint8_t)c)) result = handleFrame();
        }
        if (configured_ && hardware_.time() - last_sync_time_ > SYNC_INTERVAL_MS) requestSyncTime();
        return result;
      }

      virtual int publish(uint16_t id, const Msg *msg)
      {
        if (id >= FIRST_USER_TOPIC_ID && !configured_) return SPIN_ERR;
        int length = msg->serialize(message_out_ + FRAME_HEADER);
        if (length > OUTPUT_SIZE - FRAME_OVERHEAD) return SPIN_ERR;
        int frame = frame_in_place(message_out_, id, (uint16_t)length);
        hardware_.write(message_out_, frame);
        return frame;
      }

      Time now()
      {
        unsigned long ms = hardware_.time();
        Time t(sec_offset_ + ms / 1000UL, nsec_offset_ + (ms % 1000UL) * 1000000UL);
        if (t.nsec >= 1000000000UL) { t.sec++; t.nsec -= 1000000000UL; }
        return t;
      }

      void requestSyncTime()
      {
        Time zero;
        unsigned char payload[8];
        put(payload, zero);
        int frame = encode_frame(message_out_, rosserial_msgs::TopicInfo::ID_TIME, payload, 8);
        hardware_.write(message_out_, frame);
        rt_time_ = hardware_.time();
        last_sync_time_ = rt_time_;
      }

      void log(uint8_t level, const char *text)
      {
        rosserial_msgs::Log line;
        line.level = level;
        line.msg = text;
        publish(rosserial_msgs::TopicInfo::ID_LOG, &line);
      }
      void logdebug(const char *text) { log(rosserial_msgs::Log::ROSDEBUG, text); }
      void loginfo(const char *text) { log(rosserial_msgs::Log::INFO, text); }
      void logwarn(const char *text) { log(rosserial_msgs::Log::WARN, text); }
      void logerror(const char *text) { log(rosserial_msgs::Log::ERROR, text); }
      void logfatal(const char *text) { log(rosserial_msgs::Log::FATAL, text); }

      // Parameters: true when the host answered with exactly `length` values of the type.
      bool getParam(const char *name, int32_t *out, int length = 1, unsigned long timeout_ms = 1000)
      {
        if (!requestParam(name, timeout_ms) || (int)param_.ints_length != length) return false;
        for (int i = 0; i < length; i++) out[i] = param_.ints[i];
        return true;
      }
      bool getParam(const char *name, float *out, int length = 1, unsigned long timeout_ms = 1000)
      {
        if (!requestParam(name, timeout_ms) || (int)param_.floats_length != length) return false;
        for (int i = 0; i < length; i++) out[i] = param_.floats[i];
        return true;
      }
      bool getParam(const char *name, const char **out, int length = 1, unsigned long timeout_ms = 1000)
      {
        if (!requestParam(name, timeout_ms) || (int)param_.strings_length != length) return false;
        for (int i = 0; i < length; i++) out[i] = param_.strings[i];
        return true;
      }

    private:
      int handleFrame()
      {
        uint16_t topic = decoder_.topic_id();
        unsigned char *data = decoder_.payload();
        switch (topic)
        {
          case rosserial_msgs::TopicInfo::ID_PUBLISHER:
            negotiateTopics();
            requestSyncTime();
            last_sync_receive_time_ = hardware_.time();
            return SPIN_ERR;  // as rosserial_client: the caller's publications of this spin were not negotiated
          case rosserial_msgs::TopicInfo::ID_TIME: syncTime(data); return SPIN_OK;
          case rosserial_msgs::TopicInfo::ID_PARAMETER_REQUEST:
            param_.deserialize(data);
            param_received_ = true;
            return SPIN_OK;
          case rosserial_msgs::TopicInfo::ID_TX_STOP: configured_ = false; return SPIN_OK;
          default:
            if (topic >= FIRST_USER_TOPIC_ID && topic < FIRST_USER_TOPIC_ID + MAX_SUBSCRIBERS &&
                subscribers_[topic - FIRST_USER_TOPIC_ID])
              subscribers_[topic - FIRST_USER_TOPIC_ID]->callback(data);
            return SPIN_OK;
        }
      }

      void negotiateTopics()
      {
        rosserial_msgs::TopicInfo ti;
        for (int i = 0; i < MAX_PUBLISHERS; i++)
          if (publishers_[i])
          {
            ti.topic_id = publishers_[i]->id_;
            ti.topic_name = publishers_[i]->topic_;
            ti.message_type = publishers_[i]->msg_->getType();
            ti.md5sum = publishers_[i]->msg_->getMD5();
            ti.buffer_size = OUTPUT_SIZE;
            publish(publishers_[i]->getEndpointType(), &ti);
          }
        for (int i = 0; i < MAX_SUBSCRIBERS; i++)
          if (subscribers_[i])
          {
            ti.topic_id = subscribers_[i]->id_;
            ti.topic_name = subscribers_[i]->topic_;
            ti.message_type = subscribers_[i]->getMsgType();
            ti.md5sum = subscribers_[i]->getMsgMD5();
            ti.buffer_size = INPUT_SIZE;
            publish(subscribers_[i]->getEndpointType(), &ti);
          }
        configured_ = true;
      }

      void syncTime(unsigned char *data)
      {
        Time host;
        get(data, host);
        unsigned long now = hardware_.time();
        // The answer is half a round trip old; then remove the local clock so now() = offset + local.
        Time t = host.plusMillis((now - rt_time_) / 2);
        unsigned long ms = now;
        uint32_t local_sec = ms / 1000UL, local_nsec = (ms % 1000UL) * 1000000UL;
        if (t.nsec < local_nsec) { t.sec--; t.nsec += 1000000000UL; }
        sec_offset_ = t.sec - local_sec;
        nsec_offset_ = t.nsec - local_nsec;
        last_sync_receive_time_ = now;
      }

      bool requestParam(const char *name, unsigned long timeout_ms)
      {
        if (!configured_) return false;
        param_received_ = false;
        rosserial_msgs::RequestParamRequest req;
        req.name = name;
        publish(rosserial_msgs::TopicInfo::ID_PARAMETER_REQUEST, &req);
        unsigned long start = hardware_.time();
        while (!param_received_)
        {
          spinOnce();
          if (hardware_.time() - start > timeout_ms) return false;
        }
        return true;
      }

      Hardware hardware_;
      unsigned char message_in_[INPUT_SIZE];
      unsigned char message_out_[OUTPUT_SIZE];
      FrameDecoder decoder_;
      Publisher *publishers_[MAX_PUBLISHERS];
      Subscriber_ *subscribers_[MAX_SUBSCRIBERS];
      bool configured_;
      bool param_received_;
      rosserial_msgs::RequestParamResponse param_;
      uint32_t sec_offset_, nsec_offset_;
      unsigned long rt_time_, last_sync_time_, last_sync_receive_time_, last_byte_time_;
  };
}

#endif
