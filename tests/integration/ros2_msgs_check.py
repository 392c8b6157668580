#!/usr/bin/python3
"""The ROS 2 interface package (packaging/ros2/lapsurgie_msgs) against the IDL
the console is built from (devices/idl/lapsurgie_msgs/msg): the same
messages, and in each the same fields, in the same order, of the same types.
A ROS 2 node decodes our CDR with the .msg files, so any difference would
make it read other fields than we wrote.

    ros2_msgs_check.py --idl DIR --msg DIR [--package-xml FILE --cmake FILE]

Exit 0 when they agree; otherwise every difference is printed and exit 1.
"""
import argparse
import os
import re
import sys

# IDL type -> .msg type (ROS 2's own mapping, rosidl's "IDL definition").
IDL_TO_MSG = {
    "boolean": "bool", "double": "float64", "float": "float32", "string": "string",
    "octet": "byte", "uint8": "uint8", "int8": "int8",
    "short": "int16", "unsigned short": "uint16", "long": "int32", "unsigned long": "uint32",
    "long long": "int64", "unsigned long long": "uint64",
    "int16": "int16", "uint16": "uint16", "int32": "int32", "uint32": "uint32", "int64": "int64", "uint64": "uint64",
}


def strip_comments(text):
    return re.sub(r"//[^\n]*", "", text)


def idl_fields(path):
    """(message name, [(field, .msg type)]) of the one struct in an IDL file."""
    text = strip_comments(open(path, encoding="utf-8").read())
    match = re.search(r"struct\s+(\w+)\s*\{(.*?)\};", text, re.S)
    if not match:
        raise ValueError(f"{path}: no struct")
    fields = []
    for line in match.group(2).split(";"):
        line = " ".join(line.split())
        if not line:
            continue
        sequence = re.fullmatch(r"sequence<\s*([\w: ]+?)\s*>\s+(\w+)", line)
        if sequence:
            fields.append((sequence.group(2), msg_type(sequence.group(1), path) + "[]"))
            continue
        array = re.fullmatch(r"([\w: ]+?)\s+(\w+)\s*\[\s*(\d+)\s*\]", line)
        if array:
            fields.append((array.group(2), msg_type(array.group(1), path) + f"[{array.group(3)}]"))
            continue
        plain = re.fullmatch(r"([\w: ]+?)\s+(\w+)", line)
        if not plain:
            raise ValueError(f"{path}: cannot read field '{line}'")
        fields.append((plain.group(2), msg_type(plain.group(1), path)))
    return match.group(1), fields


def msg_type(idl_type, path):
    idl_type = idl_type.strip()
    if idl_type in IDL_TO_MSG:
        return IDL_TO_MSG[idl_type]
    scoped = re.fullmatch(r"(\w+)::msg::(\w+)", idl_type)
    if scoped:
        package, name = scoped.groups()
        return name if package == "lapsurgie_msgs" else f"{package}/{name}"
    if re.fullmatch(r"[A-Z]\w*", idl_type):  # a message of the same module (lapsurgie_msgs)
        return idl_type
    raise ValueError(f"{path}: type '{idl_type}' has no .msg mapping here")


def msg_fields(path):
    fields = []
    for number, raw in enumerate(open(path, encoding="utf-8"), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        if len(parts) != 2 or "=" in line:
            raise ValueError(f"{path}:{number}: expected 'type name' (no constants or defaults), got '{line}'")
        fields.append((parts[1], parts[0]))
    return fields


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--idl", required=True)
    ap.add_argument("--msg", required=True)
    ap.add_argument("--package-xml")
    ap.add_argument("--cmake")
    args = ap.parse_args()
    problems = []
    idl = {}
    for name in sorted(os.listdir(args.idl)):
        if name.endswith(".idl"):
            message, fields = idl_fields(os.path.join(args.idl, name))
            if message + ".idl" != name:
                problems.append(f"{name}: its struct is {message}")
            idl[message] = fields
    msgs = {n[:-4]: msg_fields(os.path.join(args.msg, n)) for n in sorted(os.listdir(args.msg)) if n.endswith(".msg")}
    for missing in sorted(set(idl) - set(msgs)):
        problems.append(f"{missing}: in the IDL, no {missing}.msg")
    for extra in sorted(set(msgs) - set(idl)):
        problems.append(f"{extra}.msg: not in the IDL")
    for message in sorted(set(idl) & set(msgs)):
        a, b = idl[message], msgs[message]
        for i in range(max(len(a), len(b))):
            left = a[i] if i < len(a) else None
            right = b[i] if i < len(b) else None
            if left != right:
                problems.append(f"{message} field {i + 1}: IDL {left}, .msg {right}")
    if args.cmake:
        listed = set(re.findall(r'"msg/(\w+)\.msg"', open(args.cmake, encoding="utf-8").read()))
        if listed != set(msgs):
            problems.append(f"{args.cmake}: generates {sorted(listed)}, the package has {sorted(msgs)}")
    if args.package_xml:
        xml = open(args.package_xml, encoding="utf-8").read()
        for needed in ("<name>lapsurgie_msgs</name>", "rosidl_interface_packages", "rosidl_default_generators"):
            if needed not in xml:
                problems.append(f"{args.package_xml}: no {needed}")
        for package in sorted({t.split("/")[0] for f in msgs.values() for _, t in f if "/" in t}):
            if f"<depend>{package}</depend>" not in xml:
                problems.append(f"{args.package_xml}: uses {package} but does not depend on it")
    for p in problems:
        print("ros2_msgs_check:", p)
    count = sum(len(f) for f in idl.values())
    print(f"ros2_msgs_check: {len(idl)} messages, {count} fields: " + ("agree" if not problems else "DIFFER"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
