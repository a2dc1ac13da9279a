"""Serial devices of the simulated robot on pseudo-terminals.

Emulators live in this package, one module each (``nano_lidar.py``, ``mega.py``,
``razor_imu.py``, ...), and register their :class:`SerialDevice` subclass with
``@register_device("<name>")``; by convention the module is named like the device. They are
found by name without editing this file::

    from rosshaun_sim.devices import available_devices, start_device
    available_devices()                      # e.g. ['mega', 'nano_lidar', 'razor_imu']
    device = start_device("nano_lidar", sim, link="/tmp/rosshaun/ttyUSB0")
    device.port.path                         # the pty slave the driver opens
"""
import importlib
import pkgutil

from .base import MemoryPort, PtyPort, SerialDevice

__all__ = ["MemoryPort", "PtyPort", "SerialDevice", "register_device", "device_class", "available_devices",
           "create_device", "start_device", "DeviceError"]

_REGISTRY = {}
_NOT_DEVICES = {"base"}


class DeviceError(LookupError):
    """No emulator of that name, or its module failed to import (the reason is given)."""


def register_device(name: str):
    """Class decorator: make a :class:`SerialDevice` subclass available as ``name``."""
    def register(cls):
        if not (isinstance(cls, type) and issubclass(cls, SerialDevice)):
            raise TypeError(f"register_device({name!r}): {cls!r} is not a SerialDevice subclass")
        cls.name = name
        _REGISTRY[name] = cls
        return cls
    return register


def _import(module: str):
    try:
        importlib.import_module(f"{__name__}.{module}")
    except ImportError as e:
        raise DeviceError(f"device module {module!r} cannot be imported: {e}") from e


def device_class(name: str):
    """The class registered as ``name``, importing ``rosshaun_sim.devices.<name>`` if needed."""
    if name not in _REGISTRY:
        modules = {m.name for m in pkgutil.iter_modules(__path__)} - _NOT_DEVICES
        if name in modules:
            _import(name)
        else:
            for module in sorted(modules):
                _import(module)
    if name not in _REGISTRY:
        raise DeviceError(f"no device emulator named {name!r}; available: {', '.join(available_devices()) or 'none'}")
    return _REGISTRY[name]


def available_devices():
    """Names of all registered emulators (every module of this package is imported)."""
    for m in pkgutil.iter_modules(__path__):
        if m.name not in _NOT_DEVICES:
            try:
                _import(m.name)
            except DeviceError:
                continue
    return sorted(_REGISTRY)


def create_device(name: str, sim, **options) -> SerialDevice:
    """An unattached emulator instance (attach a port yourself, e.g. a MemoryPort in tests)."""
    return device_class(name)(sim, **options)


def start_device(name: str, sim, link: str = None, **options) -> SerialDevice:
    """Create the emulator ``name``, give it a new pty (and the symlink ``link``), and add it to
    ``sim`` so it is stepped with the physics. ``device.port.path`` is the path for the driver."""
    device = create_device(name, sim, **options)
    device.attach(PtyPort(link))
    sim.add_device(device)
    return device
