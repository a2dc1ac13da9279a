"""rosserial_msgs: md5 sums equal rosserial's published ones, genmsg's, and the generated Python classes'."""
import pytest
from rosserial_msgs.msg import Log, TopicInfo
from rosserial_msgs.srv import RequestParam, RequestParamRequest, RequestParamResponse

from rosshaun_hw_iface.rosserial.typespec import TypeLoader, TypeNotFound

# As published with rosserial (its generated headers and client libraries carry these).
PUBLISHED = {
    "rosserial_msgs/TopicInfo": "0ad51f88fc44892f8c10684077646005",
    "rosserial_msgs/Log": "11abd731c25933261cd6183bd12d6295",
    "rosserial_msgs/RequestParam": "d7a0c2be00c9fd03cc69f2863de9c4d9",
}


@pytest.fixture(scope="module")
def loader():
    return TypeLoader()


def test_python_classes_carry_the_published_md5s():
    assert TopicInfo._md5sum == PUBLISHED["rosserial_msgs/TopicInfo"]
    assert Log._md5sum == PUBLISHED["rosserial_msgs/Log"]
    assert RequestParam._md5sum == PUBLISHED["rosserial_msgs/RequestParam"]


def test_genmsg_agrees(loader):
    assert loader.md5(loader.message("rosserial_msgs/TopicInfo")) == PUBLISHED["rosserial_msgs/TopicInfo"]
    assert loader.md5(loader.message("rosserial_msgs/Log")) == PUBLISHED["rosserial_msgs/Log"]
    srv = loader.service("rosserial_msgs/RequestParam")
    assert loader.md5(srv) == PUBLISHED["rosserial_msgs/RequestParam"]
    assert loader.md5(srv.request) == RequestParamRequest._md5sum
    assert loader.md5(srv.response) == RequestParamResponse._md5sum


def test_reserved_ids_match_the_codec():
    from rosshaun_hw_iface.rosserial import protocol
    for name in ("ID_PUBLISHER", "ID_SUBSCRIBER", "ID_SERVICE_SERVER", "ID_SERVICE_CLIENT",
                 "ID_PARAMETER_REQUEST", "ID_LOG", "ID_TIME", "ID_TX_STOP"):
        assert getattr(TopicInfo, name) == getattr(protocol, name)


def test_nested_types_resolve(loader):
    import sensor_msgs.msg
    assert loader.md5(loader.message("sensor_msgs/Imu")) == sensor_msgs.msg.Imu._md5sum


def test_unknown_type_is_named(loader):
    with pytest.raises(TypeNotFound, match="no_such_pkg/Thing"):
        loader.message("no_such_pkg/Thing")
    with pytest.raises(TypeNotFound, match="std_msgs/NoSuchSrv"):
        loader.service("std_msgs/NoSuchSrv")
