#!/usr/bin/python3
"""The CDR side of the tests' independent rosbag2 reader (rosbag2_reader.py,
docs/recording.md "The bag and the journal (files)"): the message types of
the recording written out by hand from devices/idl, an XCDR1 decoder, and
idl_types() to check the hand-written table against the IDL files.
"""
import os
import re
import struct

# ---------------------------------------------------------------- message types
# Field order and types as in devices/idl/**. Primitive names are ROS 2's;
# ("seq", T) is sequence<T>, ("array", T, n) a fixed array T name[n].
P = "geometry_msgs/msg/Pose"
H = "std_msgs/msg/Header"
TYPES = {
    "builtin_interfaces/msg/Time": [("sec", "int32"), ("nanosec", "uint32")],
    "std_msgs/msg/Header": [("stamp", "builtin_interfaces/msg/Time"), ("frame_id", "string")],
    "std_msgs/msg/Bool": [("data", "bool")],
    "geometry_msgs/msg/Point": [("x", "float64"), ("y", "float64"), ("z", "float64")],
    "geometry_msgs/msg/Quaternion": [("x", "float64"), ("y", "float64"), ("z", "float64"), ("w", "float64")],
    "geometry_msgs/msg/Pose": [("position", "geometry_msgs/msg/Point"),
                               ("orientation", "geometry_msgs/msg/Quaternion")],
    "geometry_msgs/msg/PoseStamped": [("header", H), ("pose", P)],
    "sensor_msgs/msg/JointState": [("header", H), ("name", ("seq", "string")), ("position", ("seq", "float64")),
                                   ("velocity", ("seq", "float64")), ("effort", ("seq", "float64"))],
    "sensor_msgs/msg/Joy": [("header", H), ("axes", ("seq", "float32")), ("buttons", ("seq", "int32"))],
    "crtk_msgs/msg/OperatingState": [("header", H), ("state", "string"), ("is_homed", "bool"),
                                     ("is_busy", "bool")],
    "lapsurgie_msgs/msg/ArmStatus": [("arm", "string"), ("state", "string"), ("engaged", "bool"),
                                     ("clutched", "bool"), ("fault", "bool"), ("theta1", "float64"),
                                     ("theta2", "float64"), ("insertion", "float64"), ("ik_status", "string")],
    "lapsurgie_msgs/msg/ConsoleState": [("header", H), ("arms", ("seq", "lapsurgie_msgs/msg/ArmStatus")),
                                        ("operator_present", "bool"), ("clutch", "bool"),
                                        ("robot_state", "string"), ("status_text", "string")],
    "lapsurgie_msgs/msg/BridgeArmState": [
        ("arm", "string"), ("mode", "string"), ("hold_cause", "string"), ("message", "string"),
        ("ik_status", "string"), ("position_error", "float64"), ("rotation_error", "float64"),
        ("speed_limited", "bool"), ("joint_names", ("seq", "string")), ("q_commanded", ("seq", "float64")),
        ("q_measured", ("seq", "float64")), ("lower", ("seq", "float64")), ("upper", ("seq", "float64"))],
    "lapsurgie_msgs/msg/BridgeState": [
        ("header", H), ("phase", "string"), ("weight", "float64"), ("lowstate_age", "float64"),
        ("lowstate_received", "uint64"), ("lowstate_rejected", "uint64"), ("lowstate_crc_failures", "uint64"),
        ("commands", "uint64"), ("robot_variant", "string"),
        ("arms", ("seq", "lapsurgie_msgs/msg/BridgeArmState"))],
    "lapsurgie_msgs/msg/BridgeRequest": [("header", H), ("request", "string")],
    "lapsurgie_msgs/msg/TaskEvent": [("header", H), ("t", "float64"), ("kind", "string"), ("error_type", "string"),
                                     ("arm", "string"), ("ring", "int32"), ("peg", "int32"), ("detail", "string")],
    "lapsurgie_msgs/msg/JournalEntry": [("header", H), ("loop_t", "float64"), ("kind", "string"), ("arm", "string"),
                                        ("name", "string"), ("message", "string"), ("detail_json", "string")],
    "lapsurgie_msgs/msg/MasterInput": [
        ("header", H), ("arm", "string"), ("index", "uint64"), ("t", "float64"), ("master_pose", P),
        ("gripper", "float64"), ("gripper_valid", "bool"), ("has_gripper_t", "bool"), ("gripper_t", "float64"),
        ("stamp_ns", "int64"), ("receive_wall_ns", "int64")],
    "lapsurgie_msgs/msg/VideoFrame": [
        ("header", H), ("source_sequence", "uint64"), ("pts_ns", "int64"), ("first_packet_wall_ns", "int64"),
        ("stamp_valid", "bool"), ("stamp_capture_ns", "int64"), ("stamp_frame_index", "uint64"),
        ("eye_width", "int32"), ("eye_height", "int32")],
    "lapsurgie_msgs/msg/ArmLoopTelemetry": [
        ("state", "uint8"), ("published", "bool"), ("fresh", "bool"), ("speed_clamped", "bool"),
        ("inverse_ran", "bool"), ("inverse_status", "uint8"), ("theta1", "float64"), ("theta2", "float64"),
        ("insertion", "float64"), ("position_residual", "float64"), ("orientation_residual", "float64"),
        ("jaw", "float64"), ("tracking_valid", "bool"), ("tracking_position_error", "float64"),
        ("tracking_orientation_error", "float64"), ("orientation_mode", "uint8"), ("master_fresh", "bool"),
        ("robot_link_up", "bool"), ("master_age", "float64"), ("measured_age", "float64"),
        ("master_stamp_ns", "int64"), ("command_wrist", P), ("command_tip", P),
        ("master_posted", "uint64"), ("engage", "int8"), ("measured", "bool"), ("measured_t", "float64"),
        ("measured_has_pose", "bool"), ("measured_wrist", P), ("link_lost", "bool"),
        ("link_lost_t", "float64"), ("rcm_calibration", "bool"), ("second_writer", "bool"),
        ("second_writer_t", "float64")],
    "lapsurgie_msgs/msg/LoopTelemetry": [
        ("header", H), ("t", "float64"), ("lateness", "float64"), ("compute", "float64"), ("cycle", "uint64"),
        ("events", "uint32"), ("missed_deadlines", "uint64"), ("scale", "float64"), ("clutch", "bool"),
        ("operator_present", "bool"), ("camera", "bool"), ("clutch_taps", "uint32"), ("robot", "uint8"),
        ("any_fault_latched", "bool"), ("arms", ("array", "lapsurgie_msgs/msg/ArmLoopTelemetry", 2)),
        ("inputs_taken", "bool"), ("acknowledge", "bool"), ("scale_requested", "bool"),
        ("scale_request", "float64"), ("absolute_orientation", "int8"), ("robot_state", "int8"),
        ("readiness", "int8"), ("registration_changed", "bool"), ("registration", P), ("internal_error", "bool"),
        ("internal_error_t", "float64"), ("frame_presented", "bool"), ("frame_presented_t", "float64")],
}
del P, H

# name -> (struct format, size); the size is also the alignment in XCDR1.
PRIMITIVES = {
    "bool": ("?", 1), "byte": ("B", 1), "char": ("b", 1), "int8": ("b", 1), "uint8": ("B", 1),
    "int16": ("h", 2), "uint16": ("H", 2), "int32": ("i", 4), "uint32": ("I", 4),
    "int64": ("q", 8), "uint64": ("Q", 8), "float32": ("f", 4), "float64": ("d", 8),
}


class CdrError(ValueError):
    pass


class CdrDecoder:
    """XCDR1 (plain CDR) with the 4-byte encapsulation header; alignment is
    counted from the first byte after the header."""

    def __init__(self, data):
        data = bytes(data)
        if len(data) < 4:
            raise CdrError(f"{len(data)} bytes: shorter than the encapsulation header")
        if data[0] != 0 or data[1] not in (0, 1):
            raise CdrError(f"encapsulation {data[0]:#04x} {data[1]:#04x}: only CDR_BE (00 00) and "
                           "CDR_LE (00 01) are XCDR1")
        self.order = "<" if data[1] == 1 else ">"
        self.data = data
        self.body = 4
        self.pos = 4

    def align(self, size):
        offset = (self.pos - self.body) % size
        if offset:
            self.pos += size - offset

    def take(self, count):
        if self.pos + count > len(self.data):
            raise CdrError(f"needs {count} bytes at offset {self.pos - self.body}, "
                           f"{len(self.data) - self.pos} left")
        chunk = self.data[self.pos:self.pos + count]
        self.pos += count
        return chunk

    def primitive(self, name):
        fmt, size = PRIMITIVES[name]
        self.align(size)
        raw = self.take(size)
        if name == "bool" and raw[0] not in (0, 1):
            raise CdrError(f"boolean byte {raw[0]} at offset {self.pos - 1 - self.body}")
        return struct.unpack(self.order + fmt, raw)[0]

    def string(self):
        length = self.primitive("uint32")
        if length == 0:  # some writers send an empty string without its NUL
            return ""
        raw = self.take(length)
        if raw[-1] != 0:
            raise CdrError(f"string of {length} bytes without its terminating NUL")
        return raw[:-1].decode("utf-8")

    def value(self, spec):
        if isinstance(spec, tuple):
            if spec[0] == "seq":
                return [self.value(spec[1]) for _ in range(self.primitive("uint32"))]
            if spec[0] == "array":
                return [self.value(spec[1]) for _ in range(spec[2])]
            raise CdrError(f"unknown type spec {spec!r}")
        if spec == "string":
            return self.string()
        if spec in PRIMITIVES:
            return self.primitive(spec)
        if spec not in TYPES:
            raise CdrError(f"no decoder for {spec}")
        return {field: self.value(field_spec) for field, field_spec in TYPES[spec]}

    def finish(self):
        # Writers pad the payload to a multiple of 4 bytes (and may say so in the options' low bits).
        left = len(self.data) - self.pos
        if left > 3 or any(self.data[self.pos:]):
            raise CdrError(f"{left} bytes left after the message (a field too few or of another type?)")


def decode(type_name, data):
    """The message `data` (CDR as stored in the bag) of ROS type `type_name` as nested dicts."""
    if type_name not in TYPES:
        raise CdrError(f"no decoder for {type_name}")
    decoder = CdrDecoder(data)
    try:
        message = decoder.value(type_name)
        decoder.finish()
    except (CdrError, struct.error, UnicodeDecodeError) as error:
        raise CdrError(f"{type_name}: {error}") from None
    return message


# ----------------------------------------------------------------- IDL agreement
IDL_PRIMITIVES = {
    "boolean": "bool", "octet": "byte", "char": "char", "int8": "int8", "uint8": "uint8",
    "short": "int16", "int16": "int16", "unsigned short": "uint16", "uint16": "uint16",
    "long": "int32", "int32": "int32", "unsigned long": "uint32", "uint32": "uint32",
    "long long": "int64", "int64": "int64", "unsigned long long": "uint64", "uint64": "uint64",
    "float": "float32", "double": "float64", "string": "string",
}


def idl_types(idl_root):
    """{ROS type: [(field, spec)]} of every struct under idl_root (devices/idl), in TYPES' notation."""
    out = {}
    for root, _, names in os.walk(idl_root):
        for name in sorted(names):
            if not name.endswith(".idl"):
                continue
            path = os.path.join(root, name)
            rel = os.path.relpath(path, idl_root)[:-len(".idl")].replace(os.sep, "/")
            text = re.sub(r"/\*.*?\*/", "", re.sub(r"//[^\n]*", "", open(path, encoding="utf-8").read()), flags=re.S)
            package = rel.split("/")[0]
            for match in re.finditer(r"struct\s+(\w+)\s*\{(.*?)\};", text, re.S):
                fields = []
                for member in match.group(2).split(";"):
                    member = " ".join(member.split())
                    if not member:
                        continue
                    m = re.fullmatch(r"(sequence\s*<\s*(.+?)\s*>|.+?)\s+(\w+)\s*(?:\[(\d+)\])?", member)
                    if not m:
                        raise ValueError(f"{path}: cannot read member '{member}'")

                    def spec_of(t):
                        t = " ".join(t.split())
                        if t in IDL_PRIMITIVES:
                            return IDL_PRIMITIVES[t]
                        if "::" in t:
                            return t.replace("::", "/")
                        return f"{package}/msg/{t}"
                    if m.group(2):
                        spec = ("seq", spec_of(m.group(2)))
                    else:
                        spec = spec_of(m.group(1))
                    if m.group(4):
                        spec = ("array", spec, int(m.group(4)))
                    fields.append((m.group(3), spec))
                out[f"{package}/msg/{match.group(1)}"] = fields
    return out
