#!/usr/bin/python3
"""Self-test of tests/integration/rosbag2_reader.py: a tiny bag built here
with Python's sqlite3 in rosbag2 Humble's layout, its CDR payloads packed
by hand byte for byte (little and big endian), read back and checked; the
metadata check refusing what `ros2 bag info` would show wrong; a bag whose
writer died with its WAL file; and the reader's message types against the
IDL in devices/idl.

    rosbag2_reader_selftest.py --work DIR --idl devices/idl

Exit 0 when all hold; otherwise the first failure is printed and exit 1.
"""
import argparse
import os
import shutil
import sqlite3
import struct
import subprocess
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rosbag2_reader  # noqa: E402

HUMBLE_TABLES = [
    "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);",
    "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata TEXT NOT NULL);",
    "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
    "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);",
    "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, "
    "data BLOB NOT NULL);",
    "CREATE INDEX timestamp_idx ON messages (timestamp ASC);",
]
QOS = ("- history: 1\n  depth: 1\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 9223372036\n"
       "    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  liveliness: 1\n"
       "  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n"
       "  avoid_ros_namespace_conventions: false")
TOPICS = [(1, "/lapsurgie/left/servo_cp", "geometry_msgs/msg/PoseStamped"),
          (2, "/console/teleop/enable", "std_msgs/msg/Bool"),
          (3, "/lapsurgie/left/jaw/servo_jp", "sensor_msgs/msg/JointState")]


def pose_stamped_le():
    # header.stamp sec=5 nanosec=7, frame_id "base" (len 5 incl. NUL), then padding to align
    # the doubles to 8 (body offset 8 + 4 + 5 = 17, 7 bytes -> 24), position and orientation.
    body = struct.pack("<iI", 5, 7) + struct.pack("<I", 5) + b"base\0" + b"\0" * 7
    body += struct.pack("<7d", 0.1, -0.2, 0.3, 0.0, 0.0, 0.70710678, 0.70710678)
    return b"\x00\x01\x00\x00" + body


def pose_stamped_be():
    body = struct.pack(">iI", -1, 999999999) + struct.pack(">I", 1) + b"\0" + b"\0" * 3  # "" : len 1, NUL
    body += struct.pack(">7d", 1.0, 2.0, 3.0, 0.5, 0.5, 0.5, 0.5)
    return b"\x00\x00\x00\x00" + body


def bool_le(value):
    return b"\x00\x01\x00\x00" + bytes([1 if value else 0]) + b"\0\0\0"  # padded to 4, as Fast DDS sends it


def joint_state_le():
    # stamp (8), frame_id "jaw" (4+4 = 16), name: count 1 (20), "gripper" len 8 (24 + 8 = 32),
    # position: count 1 (36), pad to 40, 0.5 (48); velocity count 0 (52); effort count 0 (56).
    body = struct.pack("<iI", 1, 2) + struct.pack("<I", 4) + b"jaw\0"
    body += struct.pack("<I", 1) + struct.pack("<I", 8) + b"gripper\0"
    body += struct.pack("<I", 1) + b"\0" * 4 + struct.pack("<d", 0.5)
    body += struct.pack("<I", 0) + struct.pack("<I", 0)
    return b"\x00\x01\x00\x00" + body


def build_bag(directory):
    """Two files as rosbag2 writes them after a split (all topics in both)."""
    os.makedirs(directory)
    name = os.path.basename(directory)
    messages = [  # (file, topic id, timestamp, data)
        (0, 1, 1000, pose_stamped_le()), (0, 2, 1500, bool_le(True)), (0, 3, 1700, joint_state_le()),
        (1, 1, 2000, pose_stamped_be()), (1, 2, 1600, bool_le(False)),
    ]
    files = []
    for index in (0, 1):
        path = f"{name}_{index}.db3"
        db = sqlite3.connect(os.path.join(directory, path))
        for sql in HUMBLE_TABLES:
            db.execute(sql)
        db.execute("INSERT INTO schema VALUES (3, 'humble')")
        for topic_id, topic, type_name in TOPICS:
            db.execute("INSERT INTO topics VALUES (?, ?, ?, 'cdr', ?)", (topic_id, topic, type_name, QOS))
        rows = [m for m in messages if m[0] == index]
        for _, topic_id, timestamp, data in rows:
            db.execute("INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?)",
                       (timestamp, topic_id, data))
        db.commit()
        db.close()
        stamps = [m[2] for m in rows]
        files.append((path, min(stamps), max(stamps) - min(stamps), len(rows)))
    counts = {t: sum(1 for m in messages if m[1] == t) for t, _, _ in TOPICS}
    qos_yaml = '"' + QOS.replace("\n", "\\n") + '"'
    lines = ["rosbag2_bagfile_information:", "  version: 5", "  storage_identifier: sqlite3",
             "  relative_file_paths:"] + [f"    - {f[0]}" for f in files] + [
        "  duration:", "    nanoseconds: 1000", "  starting_time:", "    nanoseconds_since_epoch: 1000",
        f"  message_count: {len(messages)}", "  topics_with_message_count:"]
    for topic_id, topic, type_name in TOPICS:
        lines += ["    - topic_metadata:", f"        name: {topic}", f"        type: {type_name}",
                  "        serialization_format: cdr", f"        offered_qos_profiles: {qos_yaml}",
                  f"      message_count: {counts[topic_id]}"]
    lines += ['  compression_format: ""', '  compression_mode: ""', "  files:"]
    for path, start, duration, count in files:
        lines += [f"    - path: {path}", "      starting_time:", f"        nanoseconds_since_epoch: {start}",
                  "      duration:", f"        nanoseconds: {duration}", f"      message_count: {count}"]
    with open(os.path.join(directory, "metadata.yaml"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


def near(a, b):
    return abs(a - b) < 1e-12


def check_decoding(directory):
    bag = rosbag2_reader.open_bag(directory)
    assert list(bag.topics) == [t[1] for t in TOPICS], list(bag.topics)
    assert bag.topics["/console/teleop/enable"]["offered_qos_profiles"] == QOS
    assert bag.info["topics_with_message_count"][0]["topic_metadata"]["offered_qos_profiles"] == QOS
    assert bag.metadata["rosbag2_bagfile_information"] is bag.info
    got = list(bag.messages())
    # Merged across the files by time: 1600 (file 1) comes before 1700 (file 0).
    assert [m[2] for m in got] == [1000, 1500, 1600, 1700, 2000], [m[2] for m in got]
    topic, type_name, _, pose = got[0]
    assert (topic, type_name) == ("/lapsurgie/left/servo_cp", "geometry_msgs/msg/PoseStamped")
    assert pose["header"] == {"stamp": {"sec": 5, "nanosec": 7}, "frame_id": "base"}, pose["header"]
    p, q = pose["pose"]["position"], pose["pose"]["orientation"]
    assert near(p["x"], 0.1) and near(p["y"], -0.2) and near(p["z"], 0.3), p
    assert near(q["x"], 0.0) and near(q["z"], 0.70710678) and near(q["w"], 0.70710678), q
    assert got[1][3] == {"data": True} and got[2][3] == {"data": False}, (got[1], got[2])
    joint = got[3][3]
    assert joint["header"]["frame_id"] == "jaw" and joint["name"] == ["gripper"], joint
    assert joint["position"] == [0.5] and joint["velocity"] == [] and joint["effort"] == [], joint
    big = got[4][3]
    assert big["header"] == {"stamp": {"sec": -1, "nanosec": 999999999}, "frame_id": ""}, big
    assert big["pose"]["position"] == {"x": 1.0, "y": 2.0, "z": 3.0}, big
    only = [m[2] for m in bag.messages("/console/teleop/enable")]
    assert only == [1500, 1600], only
    bag.close()
    return "decoding"


def check_metadata_checks(work, directory):
    info = rosbag2_reader.check_metadata(directory)
    assert info["message_count"] == 5
    failures = []
    # Each change is one `ros2 bag info` (or a reader) would show wrong; each must be refused.
    edits = [
        ("  message_count: 5\n", "  message_count: 6\n", "message_count"),
        ("  version: 5\n", "  version: 4\n", "version"),
        ("        serialization_format: cdr\n", "        serialization_format: json\n", "serialization_format"),
        ("    nanoseconds: 1000\n", "    nanoseconds: 999\n", "duration"),
        ("    nanoseconds_since_epoch: 1000\n    ", "    nanoseconds_since_epoch: 1001\n    ", "starting_time"),
        ("      message_count: 2\n", "      message_count: 1\n", "message_count"),
    ]
    for old, new, what in edits:
        copy = os.path.join(work, "edited")
        shutil.rmtree(copy, ignore_errors=True)
        shutil.copytree(directory, copy)
        path = os.path.join(copy, "metadata.yaml")
        text = open(path, encoding="utf-8").read()
        assert old in text, f"edit {old!r} does not apply"
        open(path, "w", encoding="utf-8").write(text.replace(old, new, 1))
        try:
            rosbag2_reader.check_metadata(copy)
            failures.append(f"{what}: {new.strip()!r} was not refused")
        except AssertionError as error:
            if what not in str(error):
                failures.append(f"{what}: refused for another reason: {error}")
    # A killed writer's metadata.yaml may lag the files by a commit, never lead them.
    copy = os.path.join(work, "edited")
    shutil.rmtree(copy)
    shutil.copytree(directory, copy)
    db = sqlite3.connect(os.path.join(copy, os.path.basename(directory) + "_1.db3"))
    db.execute("INSERT INTO messages (timestamp, topic_id, data) VALUES (2100, 2, ?)", (bool_le(True),))
    db.commit()
    db.close()
    try:
        rosbag2_reader.check_metadata(copy)
        failures.append("a file holding more than metadata.yaml says was not refused")
    except AssertionError as error:
        assert "message_count" in str(error), error
    rosbag2_reader.check_metadata(copy, killed=True)
    path = os.path.join(copy, "metadata.yaml")
    text = open(path, encoding="utf-8").read()
    open(path, "w", encoding="utf-8").write(text.replace("  message_count: 5\n", "  message_count: 7\n"))
    try:
        rosbag2_reader.check_metadata(copy, killed=True)
        failures.append("killed=True took a metadata.yaml counting more than the files hold")
    except AssertionError as error:
        assert "message_count" in str(error), error
    # A listed file that is missing.
    copy = os.path.join(work, "edited")
    shutil.rmtree(copy)
    shutil.copytree(directory, copy)
    os.remove(os.path.join(copy, os.path.basename(directory) + "_1.db3"))
    try:
        rosbag2_reader.check_metadata(copy)
        failures.append("a missing .db3 file was not refused")
    except AssertionError as error:
        assert "missing" in str(error), error
    assert not failures, failures
    return "check_metadata"


def check_cdr_errors():
    for data, what in [(b"\x00\x01\x00\x00\x02\0\0\0", "boolean byte"),
                       (b"\x00\x03\x00\x00\x01\0\0\0", "encapsulation"),
                       (bool_le(True) + b"\0\0\0\0\x01", "left after"),
                       (pose_stamped_le()[:-8], "needs 8 bytes")]:
        try:
            rosbag2_reader.decode("std_msgs/msg/Bool" if len(data) < 20 else "geometry_msgs/msg/PoseStamped", data)
        except rosbag2_reader.CdrError as error:
            assert what in str(error), (what, str(error))
            continue
        raise AssertionError(f"{data!r} was decoded")
    return "cdr errors"


def check_yaml():
    text = ('top:\n  a: 1\n  b: "x\\ny \\"q\\""\n  c: \'it\'\'s\'\n  empty: []\n  list:\n    - 1\n    - two\n'
            '  maps:\n    - k: v\n      n:\n        deep: true\n    -\n      k: w\n  same_indent:\n  - s\n# comment\n')
    parsed = rosbag2_reader.parse_yaml(text)
    expected = {"top": {"a": 1, "b": 'x\ny "q"', "c": "it's", "empty": [], "list": [1, "two"],
                        "maps": [{"k": "v", "n": {"deep": True}}, {"k": "w"}], "same_indent": ["s"]}}
    assert parsed == expected, parsed
    for bad in ["a: {b: 1}\n", "a: 1\na: 2\n", "a:\n\t- 1\n", "a: \"open\n"]:
        try:
            rosbag2_reader.parse_yaml(bad)
        except rosbag2_reader.YamlError:
            continue
        raise AssertionError(f"{bad!r} was parsed")
    return "yaml"


WAL_CHILD = r"""
import os, sqlite3, sys
db = sqlite3.connect(sys.argv[1], isolation_level=None)
db.execute("PRAGMA journal_mode=WAL")
for sql in sys.argv[2].split("\n"):
    db.execute(sql)
db.execute("INSERT INTO topics VALUES (1, '/a', 'std_msgs/msg/Bool', 'cdr', '')")
db.execute("BEGIN")
for t in range(10):
    db.execute("INSERT INTO messages (timestamp, topic_id, data) VALUES (?, 1, ?)", (t, bytes([0, 1, 0, 0, 1, 0, 0, 0])))
db.execute("COMMIT")
db.execute("BEGIN")
db.execute("INSERT INTO messages (timestamp, topic_id, data) VALUES (99, 1, x'0001000001000000')")
os._exit(0)  # dies inside a transaction, WAL and shm files left behind
"""


def check_killed_writer(work):
    directory = os.path.join(work, "killed")
    os.makedirs(directory)
    db_path = os.path.join(directory, "killed_0.db3")
    subprocess.run([sys.executable, "-c", WAL_CHILD, db_path, "\n".join(HUMBLE_TABLES)], check=True)
    assert os.path.exists(db_path + "-wal"), "no WAL file: the test would not test reading one"
    bag = rosbag2_reader.open_bag(directory)  # no metadata.yaml: the .db3 file found in the directory
    stamps = [m[2] for m in bag.messages()]
    assert stamps == list(range(10)), stamps
    bag.close()
    return "killed writer"


def check_idl(idl_root):
    idl = rosbag2_reader.idl_types(idl_root)
    problems = []
    for name, fields in rosbag2_reader.TYPES.items():
        if name not in idl:
            problems.append(f"{name}: not in {idl_root}")
        elif idl[name] != fields:
            problems.append(f"{name}: the reader has {fields}, the IDL {idl[name]}")
    assert not problems, "\n".join(problems)
    return "types agree with the IDL"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--work", required=True)
    parser.add_argument("--idl", required=True)
    args = parser.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    directory = os.path.join(args.work, "tiny")
    build_bag(directory)
    checks = [lambda: check_decoding(directory), lambda: check_metadata_checks(args.work, directory),
              check_cdr_errors, check_yaml, lambda: check_killed_writer(args.work), lambda: check_idl(args.idl)]
    for check in checks:
        try:
            print("ok:", check())
        except Exception:  # noqa: BLE001 (every failure is reported the same way)
            traceback.print_exc()
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
