"""Writes the C++ message headers of a ros_lib (rosserial's Arduino message library).

One header per message, ``OUT/<package>/<Type>.h``, declaring ``<package>::<Type>`` derived from
``ros::Msg`` (firmware/ros_lib/ros/msg.h) with ``serialize``, ``deserialize``, ``getType`` and
``getMD5``; one per service with ``<Type>Request``, ``<Type>Response`` and ``<Type>``. The md5 sums
are genmsg's. Nested types are generated too. Layout as rosserial's ros_lib: strings are
``const char*``, variable-length arrays are ``<name>_length`` + ``st_<name>`` + a pointer that
``deserialize`` grows with realloc, fixed-length arrays are C arrays. Elements of variable-length arrays are bit-copied from ``st_<name>`` into the
realloc'ed storage, as ros_lib does (no heap objects with constructors on the AVR); the casts to
void* say so to the compiler.

Command line (the firmware build runs it; nothing generated is committed)::

    python3 -m rosshaun_hw_iface.rosserial.generator OUT_DIR [PACKAGE | PACKAGE/Type ...]

With no types it writes ``FIRMWARE_TYPES``.
"""
import argparse
import os
import sys

import genmsg
import genmsg.msgs

from .typespec import TypeLoader, TypeNotFound

# What the Rosshaun firmware uses: whole packages, plus the geometry/sensor types it needs.
FIRMWARE_TYPES = ("std_msgs", "rosserial_msgs", "rosshaun_msgs", "geometry_msgs/Twist",
                  "geometry_msgs/Vector3", "geometry_msgs/Quaternion", "sensor_msgs/Imu", "sensor_msgs/Range")

PRIMITIVES = {
    "bool": "bool", "int8": "int8_t", "uint8": "uint8_t", "byte": "int8_t", "char": "uint8_t",
    "int16": "int16_t", "uint16": "uint16_t", "int32": "int32_t", "uint32": "uint32_t",
    "int64": "int64_t", "uint64": "uint64_t", "float32": "float", "float64": "double",
    "string": "const char*", "time": "ros::Time", "duration": "ros::Duration",
}


class GeneratorError(ValueError):
    pass


def cpp_type(base_type):
    if base_type in PRIMITIVES:
        return PRIMITIVES[base_type]
    package, name = genmsg.package_resource_name(base_type)
    return f"{package}::{name}"


def _put(base_type, expr):
    if base_type == "string":
        return f"offset += ros::put_string(outbuffer + offset, {expr});"
    if base_type in PRIMITIVES:
        return f"offset += ros::put(outbuffer + offset, {expr});"
    return f"offset += {expr}.serialize(outbuffer + offset);"


def _get(base_type, expr):
    if base_type == "string":
        return f"offset += ros::get_string(inbuffer + offset, {expr});"
    if base_type in PRIMITIVES:
        return f"offset += ros::get(inbuffer + offset, {expr});"
    return f"offset += {expr}.deserialize(inbuffer + offset);"


def _default(base_type):
    if base_type == "string":
        return '""'
    if base_type in ("time", "duration") or base_type not in PRIMITIVES:
        return None
    return "false" if base_type == "bool" else "0"


def _constant(const):
    ctype = PRIMITIVES.get(const.type)
    if const.type == "string":
        text = const.val.replace("\\", "\\\\").replace('"', '\\"')
        return f'      static constexpr const char* {const.name} = "{text}";'
    if const.type in ("float32", "float64"):
        return f"      static constexpr {ctype} {const.name} = {float(const.val)!r};"
    if const.type == "bool":
        return f"      enum {{ {const.name} = {1 if const.val else 0} }};"
    value = int(const.val)
    if -2 ** 15 <= value < 2 ** 15:  # fits an enum on a 16-bit-int AVR
        return f"      enum {{ {const.name} = {value} }};"
    suffix = "ULL" if const.type.startswith("uint") else "LL"
    return f"      static constexpr {ctype} {const.name} = {value}{suffix};"


def message_class(spec, class_name, type_name, md5):
    """The C++ class of one message spec (a message, or one half of a service)."""
    decl, init, ser, deser = [], [], [], []
    for field in spec.parsed_fields():
        base, name = field.base_type, field.name
        ctype = cpp_type(base)
        if field.is_array and field.array_len is None:
            decl += [f"      uint32_t {name}_length;", f"      typedef {ctype} _{name}_type;",
                     f"      _{name}_type st_{name};", f"      _{name}_type* {name};"]
            init += [f"{name}_length(0)", f"{name}(nullptr)"]
            ser += [f"offset += ros::put(outbuffer + offset, this->{name}_length);",
                    f"for (uint32_t i = 0; i < this->{name}_length; i++) {{",
                    f"  {_put(base, f'this->{name}[i]')}", "}"]
            deser += [f"uint32_t {name}_lengthT;",
                      f"offset += ros::get(inbuffer + offset, {name}_lengthT);",
                      f"if ({name}_lengthT > this->{name}_length)",
                      f"  this->{name} = (_{name}_type*)realloc((void*)this->{name}, {name}_lengthT * sizeof(_{name}_type));",
                      f"this->{name}_length = {name}_lengthT;",
                      f"for (uint32_t i = 0; i < this->{name}_length; i++) {{",
                      f"  {_get(base, f'this->st_{name}')}",
                      f"  memcpy((void*)&(this->{name}[i]), (const void*)&(this->st_{name}), sizeof(_{name}_type));", "}"]
        elif field.is_array:
            decl += [f"      {ctype} {name}[{field.array_len}];"]
            ser += [f"for (uint32_t i = 0; i < {field.array_len}; i++) {{", f"  {_put(base, f'this->{name}[i]')}", "}"]
            deser += [f"for (uint32_t i = 0; i < {field.array_len}; i++) {{", f"  {_get(base, f'this->{name}[i]')}", "}"]
            if _default(base) is not None:
                init += [f"{name}()"]
        else:
            decl += [f"      typedef {ctype} _{name}_type;", f"      _{name}_type {name};"]
            ser += [_put(base, f"this->{name}")]
            deser += [_get(base, f"this->{name}")]
            if _default(base) is not None:
                init += [f"{name}({_default(base)})"]
    consts = [_constant(c) for c in spec.constants]
    ctor = f"      {class_name}()" + (":\n        " + ",\n        ".join(init) if init else "") + "\n      {\n      }"
    body = "\n".join(f"        {line}" for line in ser) or "        (void)outbuffer;"
    dbody = "\n".join(f"        {line}" for line in deser) or "        (void)inbuffer;"
    return f"""  class {class_name} : public ros::Msg
  {{
    public:
{chr(10).join(decl)}
{chr(10).join(consts)}

{ctor}

      virtual int serialize(unsigned char *outbuffer) const
      {{
        int offset = 0;
{body}
        return offset;
      }}

      virtual int deserialize(unsigned char *inbuffer)
      {{
        int offset = 0;
{dbody}
        return offset;
      }}

      virtual const char * getType() const {{ return "{type_name}"; }}
      virtual const char * getMD5() const {{ return "{md5}"; }}
  }};
"""


def _includes(specs, own_type):
    deps = set()
    for spec in specs:
        for field in spec.parsed_fields():
            if not field.is_builtin:
                deps.add(field.base_type)
    deps.discard(own_type)
    return sorted(deps)


def _header(guard, package, includes, classes):
    lines = [f"// Generated by rosshaun_hw_iface.rosserial.generator from the .msg/.srv files; do not edit.",
             f"#ifndef {guard}", f"#define {guard}", "", "#include <stdint.h>", "#include <string.h>",
             "#include <stdlib.h>", '#include "ros/msg.h"']
    lines += [f'#include "{dep}.h"' for dep in includes]
    lines += ["", f"namespace {package}", "{", ""] + classes + ["}", "#endif", ""]
    return "\n".join(lines)


def message_header(loader, type_name):
    spec = loader.message(type_name)
    package, name = genmsg.package_resource_name(type_name)
    return _header(f"_ROS_{package}_{name}_h", package, _includes([spec], type_name),
                   [message_class(spec, name, type_name, loader.md5(spec))]), _nested([spec])


def service_header(loader, type_name):
    spec = loader.service(type_name)
    package, name = genmsg.package_resource_name(type_name)
    upper = name.upper()
    classes = [f'  static const char {upper}[] = "{type_name}";', "",
               message_class(spec.request, name + "Request", type_name, loader.md5(spec.request)).replace(
                   f'return "{type_name}";', f"return {upper};"),
               message_class(spec.response, name + "Response", type_name, loader.md5(spec.response)).replace(
                   f'return "{type_name}";', f"return {upper};"),
               f"  class {name} {{\n    public:\n      typedef {name}Request Request;\n"
               f"      typedef {name}Response Response;\n  }};\n"]
    return (_header(f"_ROS_SERVICE_{package}_{name}_h", package,
                    _includes([spec.request, spec.response], type_name), classes),
            _nested([spec.request, spec.response]))


def _nested(specs):
    return {f.base_type for spec in specs for f in spec.parsed_fields() if not f.is_builtin}


def _package_types(loader, package):
    folder = loader.package_dir(package)
    if folder is None:
        raise GeneratorError(f"package {package} not found")
    found = []
    for kind in ("msg", "srv"):
        path = os.path.join(folder, kind)
        if os.path.isdir(path):
            found += [(kind, f"{package}/{f[:-4]}") for f in sorted(os.listdir(path)) if f.endswith("." + kind)]
    return found


def _write_if_changed(path, text):
    if os.path.exists(path):
        with open(path) as f:
            if f.read() == text:
                return False
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    return True


def generate(out_dir, items=FIRMWARE_TYPES, loader=None):
    """Writes the headers of ``items`` (packages or package/Type) and their nested types; returns
    {type name: header path}."""
    loader = loader or TypeLoader()
    pending = []
    for item in items:
        if "/" in item:
            kind = "srv" if loader.is_service(item) else "msg"
            pending.append((kind, item))
        else:
            pending += _package_types(loader, item)
    written = {}
    while pending:
        kind, type_name = pending.pop()
        if type_name in written:
            continue
        try:
            text, nested = (service_header if kind == "srv" else message_header)(loader, type_name)
        except TypeNotFound as exc:
            raise GeneratorError(str(exc)) from exc
        package, name = genmsg.package_resource_name(type_name)
        path = os.path.join(out_dir, package, name + ".h")
        _write_if_changed(path, text)
        written[type_name] = path
        pending += [("msg", t) for t in nested if t not in written]
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out_dir", help="folder to write <package>/<Type>.h into")
    parser.add_argument("types", nargs="*", default=list(FIRMWARE_TYPES), help="packages or package/Type names")
    args = parser.parse_args(argv)
    try:
        written = generate(args.out_dir, args.types)
    except GeneratorError as exc:
        print(f"ros_lib generator: {exc}", file=sys.stderr)
        return 1
    print(f"ros_lib generator: {len(written)} headers in {args.out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
