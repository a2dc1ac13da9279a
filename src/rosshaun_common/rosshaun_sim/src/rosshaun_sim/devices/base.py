"""Pty plumbing for emulated serial devices, stepped on simulated time.

A device emulator subclasses :class:`SerialDevice`, registers itself by name, and implements
``on_receive`` (bytes the host driver wrote) and ``update`` (called every physics step). It
calls ``send`` to answer; the bytes leave at the device's baud rate measured in sim time, so a
115200-baud link carries 11520 bytes per simulated second whatever the real-time factor::

    from rosshaun_sim.devices import SerialDevice, register_device

    @register_device("echo")
    class Echo(SerialDevice):
        baudrate = 9600

        def on_receive(self, data, now):
            self.send(data)

        def update(self, now):
            pass            # read self.sim (physics, sensors) and send() when due

A :class:`PtyPort` gives each device a pseudo-terminal: the driver opens ``port.path`` (or the
stable symlink, e.g. ``/tmp/rosshaun/ttyUSB0``) exactly as it opens /dev/ttyUSB0 on the robot.
:class:`MemoryPort` does the same in memory for unit tests of an emulator without a pty.
"""
import errno
import os
import termios
import tty


class PtyPort:
    """A pseudo-terminal pair. The emulator owns the master side; ``path`` is the slave the host
    driver opens. ``link``, if given, is a symlink to ``path`` created atomically (and removed
    on :meth:`close`), so launch files can name a stable path."""

    def __init__(self, link: str = None):
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave, termios.TCSANOW)  # no echo, no line editing: bytes pass unchanged
        os.set_blocking(self._master, False)
        self.path = os.ttyname(self._slave)
        self.link = None
        if link:
            os.makedirs(os.path.dirname(os.path.abspath(link)), exist_ok=True)
            tmp = f"{link}.{os.getpid()}.tmp"
            if os.path.lexists(tmp):
                os.unlink(tmp)
            os.symlink(self.path, tmp)
            os.replace(tmp, link)
            self.link = link

    def read(self) -> bytes:
        """Everything the host has written so far (b'' if nothing); never blocks."""
        chunks = []
        while True:
            try:
                data = os.read(self._master, 4096)
            except BlockingIOError:
                break
            except OSError as e:
                if e.errno == errno.EIO:  # no process has the slave open right now
                    break
                raise
            if not data:
                break
            chunks.append(data)
        return b"".join(chunks)

    def write(self, data: bytes) -> int:
        """Write what the pty takes without blocking; returns the number of bytes written."""
        try:
            return os.write(self._master, data)
        except BlockingIOError:
            return 0
        except OSError as e:
            if e.errno == errno.EIO:
                return 0
            raise

    def close(self):
        for fd in (self._master, self._slave):
            try:
                os.close(fd)
            except OSError:
                pass
        if self.link and os.path.islink(self.link) and os.readlink(self.link) == self.path:
            os.unlink(self.link)


class MemoryPort:
    """An in-memory stand-in for :class:`PtyPort`: ``host_write`` feeds the device,
    ``host_read`` takes what the device sent."""

    path = "<memory>"

    def __init__(self):
        self._to_device = bytearray()
        self._to_host = bytearray()

    def host_write(self, data: bytes):
        self._to_device += data

    def host_read(self) -> bytes:
        data = bytes(self._to_host)
        self._to_host.clear()
        return data

    def read(self) -> bytes:
        data = bytes(self._to_device)
        self._to_device.clear()
        return data

    def write(self, data: bytes) -> int:
        self._to_host += data
        return len(data)

    def close(self):
        pass


class SerialDevice:
    """Base class of an emulated serial device.

    Subclasses set ``baudrate`` (bits per second; 10 bits per byte on the wire) and implement
    :meth:`on_receive` and :meth:`update`. The simulation calls :meth:`step` after every physics
    step (``sim.add_device``); ``self.sim`` is the :class:`~rosshaun_sim.simulation.Simulation`
    (``sim.time``, ``sim.robot``, ``sim.sensors``, ``sim.dims``, ``sim.rng``, ``sim.world``).
    Constructor keyword options come from the registry call (``create_device(name, sim, **options)``).
    """

    name = "serial_device"
    baudrate = 115200
    max_queue = 65536          # bytes waiting for the host beyond this are dropped (counted)

    def __init__(self, sim, **options):
        self.sim = sim
        self.options = options
        self.port = None
        self._queue = bytearray()
        self._credit = 0.0
        self._last_time = None
        self.bytes_sent = 0
        self.bytes_received = 0
        self.bytes_dropped = 0

    # ---------------------------------------------------------------- for emulator subclasses
    def on_receive(self, data: bytes, now: float):
        """Bytes the host wrote since the last step arrived at sim time ``now`` [s]."""

    def update(self, now: float):
        """Called every physics step at sim time ``now`` [s], after :meth:`on_receive`."""

    def send(self, data: bytes):
        """Queue bytes for the host; they leave at ``baudrate`` on sim time."""
        self._queue += data
        overflow = len(self._queue) - self.max_queue
        if overflow > 0:
            del self._queue[:overflow]
            self.bytes_dropped += overflow

    @property
    def pending(self) -> int:
        """Bytes queued but not yet on the wire."""
        return len(self._queue)

    # ----------------------------------------------------------------------------- plumbing
    def attach(self, port):
        """Connect to a :class:`PtyPort` or :class:`MemoryPort`."""
        self.port = port

    def step(self, now: float):
        if self.port is not None:
            data = self.port.read()
            if data:
                self.bytes_received += len(data)
                self.on_receive(data, now)
        self.update(now)
        self._pump(now)

    def _pump(self, now: float):
        if self._last_time is None:
            self._last_time = now
        self._credit += (now - self._last_time) * self.baudrate / 10.0
        self._last_time = now
        if not self._queue:
            self._credit = min(self._credit, 1.0)  # an idle line saves up no bandwidth
            return
        n = int(min(self._credit, len(self._queue)))
        if n <= 0 or self.port is None:
            return
        written = self.port.write(bytes(self._queue[:n]))
        del self._queue[:written]
        self._credit -= written
        self.bytes_sent += written

    def close(self):
        if self.port is not None:
            self.port.close()
