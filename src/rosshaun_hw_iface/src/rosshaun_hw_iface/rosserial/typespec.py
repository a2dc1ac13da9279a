"""Message and service definitions loaded from their .msg/.srv files with genmsg.

The md5 sums here are genmsg's own computation (the one genpy and gencpp use), so the C++ headers
written by the generator carry the same sums as the Python classes the bridge resolves.
"""
import os

import genmsg
import genmsg.msg_loader
import rospkg


class TypeNotFound(LookupError):
    """No .msg/.srv file for a type name in the packages ROS knows."""


class TypeLoader:
    """Loads specs by ``package/Type`` name.

    ``package_paths`` maps package -> package folder; by default every package rospkg finds on
    ROS_PACKAGE_PATH. Nested types are resolved through the same map.
    """

    def __init__(self, package_paths=None):
        if package_paths is None:
            rospack = rospkg.RosPack()
            package_paths = {name: rospack.get_path(name) for name in rospack.list()}
        self._paths = dict(package_paths)
        self._search_path = {name: [os.path.join(folder, "msg")] for name, folder in self._paths.items()}
        self._context = genmsg.MsgContext.create_default()

    def message(self, type_name):
        """The genmsg MsgSpec of ``package/Type`` with its nested types loaded."""
        try:
            spec = genmsg.msg_loader.load_msg_by_type(self._context, type_name, self._search_path)
            genmsg.msg_loader.load_depends(self._context, spec, self._search_path)
        except (genmsg.MsgNotFound, genmsg.InvalidMsgSpec, OSError) as exc:
            raise TypeNotFound(f"message type {type_name}: {exc}") from exc
        return spec

    def service(self, type_name):
        """The genmsg SrvSpec of ``package/Type`` with request and response loaded."""
        package, name = genmsg.package_resource_name(type_name)
        path = os.path.join(self._paths.get(package, ""), "srv", name + ".srv")
        if package not in self._paths or not os.path.isfile(path):
            raise TypeNotFound(f"service type {type_name}: no file {path}")
        try:
            spec = genmsg.msg_loader.load_srv_from_file(self._context, path, type_name)
            genmsg.msg_loader.load_depends(self._context, spec, self._search_path)
        except (genmsg.MsgNotFound, genmsg.InvalidMsgSpec) as exc:
            raise TypeNotFound(f"service type {type_name}: {exc}") from exc
        return spec

    def package_dir(self, package):
        """The package's folder, None if ROS does not know it."""
        return self._paths.get(package)

    def is_service(self, type_name):
        """True if ``package/Type`` names a .srv file (and no .msg file)."""
        package, name = genmsg.package_resource_name(type_name)
        folder = self._paths.get(package)
        return bool(folder) and not os.path.isfile(os.path.join(folder, "msg", name + ".msg")) and \
            os.path.isfile(os.path.join(folder, "srv", name + ".srv"))

    def md5(self, spec):
        """genmsg's md5 sum of a loaded MsgSpec or SrvSpec."""
        return genmsg.compute_md5(self._context, spec)
