"""Our rosserial: wire-compatible with rosserial protocol version 2 (hydro and later).

``protocol``  frame codec and reserved topic ids (shared by both ends)
``bridge``    the host side: what rosserial_python's serial_node does, as a ROS-free core
``client``    the device side in Python (for device emulators), like rosserial_client's NodeHandle
``generator`` writes the C++ message headers (ros_lib) for the firmware
"""
