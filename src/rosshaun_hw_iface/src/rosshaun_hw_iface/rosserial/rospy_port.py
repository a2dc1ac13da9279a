"""The bridge's RosPort on rospy, and link status -> diagnostic_msgs (the ROS layer of the bridge)."""
import roslib.message
import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from std_msgs.msg import Header

from .bridge import RosPort

_LOGGERS = (rospy.logdebug, rospy.loginfo, rospy.logwarn, rospy.logerr, rospy.logfatal)


class RospyPort(RosPort):
    def message_class(self, type_name):
        cls = roslib.message.get_message_class(type_name)
        if cls is None:
            raise LookupError(f"no Python message class for {type_name}")
        return cls

    def service_class(self, type_name):
        cls = roslib.message.get_service_class(type_name)
        if cls is None:
            raise LookupError(f"no Python service class for {type_name}")
        return cls

    def publisher(self, topic, msg_class):
        rospy.loginfo("rosserial: publishing %s [%s]", topic, msg_class._type)
        return rospy.Publisher(topic, msg_class, queue_size=10)

    def subscriber(self, topic, msg_class, callback):
        rospy.loginfo("rosserial: subscribing %s [%s]", topic, msg_class._type)
        return rospy.Subscriber(topic, msg_class, callback, queue_size=10)

    def service_server(self, name, srv_class, handler):
        rospy.loginfo("rosserial: serving %s [%s] for the device", name, srv_class._type)
        return rospy.Service(name, srv_class, handler)

    def service_proxy(self, name, srv_class):
        rospy.loginfo("rosserial: the device calls %s [%s]", name, srv_class._type)
        return rospy.ServiceProxy(name, srv_class)

    def get_param(self, name):
        return rospy.get_param(name)

    def log(self, level, text):
        _LOGGERS[level](text)

    def now(self):
        t = rospy.Time.now()
        return t.secs, t.nsecs


def diagnostics(status, name, stamp):
    """A DiagnosticArray with one status for the link."""
    return DiagnosticArray(header=Header(stamp=stamp), status=[DiagnosticStatus(
        level=status.level, name=name, message=status.message, hardware_id=name.split(": ", 1)[-1],
        values=[KeyValue(key=k, value=v) for k, v in status.values])])
