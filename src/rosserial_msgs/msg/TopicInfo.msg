# One endpoint of a rosserial device, sent on the id of its kind during topic negotiation.
# The field list and constants are rosserial's own: they fix the md5 sum the devices expect.

# reserved topic ids
uint16 ID_PUBLISHER=0
uint16 ID_SUBSCRIBER=1
uint16 ID_SERVICE_SERVER=2
uint16 ID_SERVICE_CLIENT=4
uint16 ID_PARAMETER_REQUEST=6
uint16 ID_LOG=7
uint16 ID_TIME=10
uint16 ID_TX_STOP=11

uint16 topic_id        # the id the device uses for this endpoint's frames
string topic_name
string message_type    # package/Type of the message (or of the service, for service endpoints)
string md5sum          # md5 sum of that type as the device was built with it
int32 buffer_size      # the device's buffer for this endpoint [bytes]
