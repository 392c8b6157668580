#!/usr/bin/python3
"""An independent reader of rosbag2 sqlite3 bags for the integration tests
(docs/recording.md "The bag and the journal (files)"): Python's sqlite3, a
parser for the YAML subset of metadata.yaml and a CDR (XCDR1) decoder with
the message types of the recording written out by hand from devices/idl
(rosbag2_cdr.py).
Nothing here shares code with the console's writer.

    bag = open_bag(directory)
    bag.info                 # metadata.yaml's rosbag2_bagfile_information (dict)
    bag.metadata             # the whole parsed metadata.yaml (dict)
    bag.topics               # {name: {"name", "type", "serialization_format", "offered_qos_profiles"}}
    for topic, type_name, timestamp_ns, message in bag.messages(topic=None): ...
    check_metadata(directory)  # what `ros2 bag info` needs; AssertionError says what is wrong
    check_metadata(directory, killed=True)  # the same for a killed writer (metadata.yaml may lag a commit)

A bag whose writer was killed opens too (the .db3 files are read read-only,
a WAL file beside them included; .db3 files metadata.yaml does not list yet
are read after the listed ones).
"""
import heapq
import os
import re
import sqlite3
import sys
import urllib.parse

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from rosbag2_cdr import TYPES, CdrDecoder, CdrError, decode, idl_types  # noqa: F401,E402 (re-exported)


# ------------------------------------------------------------------------- YAML
class YamlError(ValueError):
    pass


def _unquote(text, where):
    text = text.rstrip()
    if text.startswith('"'):
        if len(text) < 2 or not text.endswith('"'):
            raise YamlError(f"{where}: unterminated double-quoted scalar")
        out, i, body = [], 0, text[1:-1]
        escapes = {"n": "\n", "t": "\t", "r": "\r", "0": "\0", '"': '"', "\\": "\\", "/": "/", " ": " "}
        while i < len(body):
            c = body[i]
            if c != "\\":
                out.append(c)
                i += 1
                continue
            e = body[i + 1] if i + 1 < len(body) else ""
            if e in escapes:
                out.append(escapes[e])
                i += 2
            elif e in ("x", "u", "U"):
                n = {"x": 2, "u": 4, "U": 8}[e]
                out.append(chr(int(body[i + 2:i + 2 + n], 16)))
                i += 2 + n
            else:
                raise YamlError(f"{where}: unknown escape \\{e}")
        return "".join(out)
    if text.startswith("'"):
        if len(text) < 2 or not text.endswith("'"):
            raise YamlError(f"{where}: unterminated single-quoted scalar")
        return text[1:-1].replace("''", "'")
    if text[:1] in ("{", "&", "*", "!", "|", ">") or (text.startswith("[") and text != "[]"):
        raise YamlError(f"{where}: only block style and plain or quoted scalars are read")
    if text == "[]":
        return []
    if text in ("~", "null"):
        return None
    if re.fullmatch(r"-?[0-9]+", text):
        return int(text)
    if text in ("true", "false"):
        return text == "true"
    return text


def _key_colon(text):
    quote = None
    i = 0
    while i < len(text):
        c = text[i]
        if quote == '"' and c == "\\":
            i += 2
            continue
        if quote:
            if c == quote:
                quote = None
        elif c in "\"'" and i == 0:
            quote = c
        elif c == ":" and (i + 1 == len(text) or text[i + 1] == " "):
            return i
        i += 1
    return -1


def parse_yaml(text, where="yaml"):
    """The block-style YAML subset metadata.yaml uses, as dicts, lists, ints, bools and strs."""
    lines = []
    for number, raw in enumerate(text.split("\n"), 1):
        stripped = raw.rstrip()
        content = stripped.lstrip(" ")
        if not content or content.startswith("#") or content in ("---", "..."):
            continue
        if "\t" in stripped[:len(stripped) - len(content)]:
            raise YamlError(f"{where}: line {number}: a tab in the indentation")
        lines.append([number, len(stripped) - len(content), content])
    pos = [0]

    def is_item(content):
        return content == "-" or content.startswith("- ")

    def block(indent):
        return sequence(indent) if is_item(lines[pos[0]][2]) else mapping(indent)

    def child(indent, after_key):
        if pos[0] >= len(lines):
            return None
        number, line_indent, content = lines[pos[0]]
        if line_indent > indent:
            return block(line_indent)
        if after_key and line_indent == indent and is_item(content):
            return sequence(indent)
        return None

    def sequence(indent):
        out = []
        while pos[0] < len(lines) and lines[pos[0]][1] == indent and is_item(lines[pos[0]][2]):
            line = lines[pos[0]]
            rest = line[2][1:]
            skip = len(rest) - len(rest.lstrip(" "))
            rest = rest.lstrip(" ")
            if not rest:
                pos[0] += 1
                out.append(child(indent, False))
            elif _key_colon(rest) >= 0 or is_item(rest):
                line[1], line[2] = indent + 1 + skip, rest
                out.append(block(line[1]))
            else:
                out.append(_unquote(rest, f"{where}: line {line[0]}"))
                pos[0] += 1
        return out

    def mapping(indent):
        out = {}
        while pos[0] < len(lines) and lines[pos[0]][1] == indent and not is_item(lines[pos[0]][2]):
            number, _, content = lines[pos[0]]
            colon = _key_colon(content)
            if colon < 0:
                raise YamlError(f"{where}: line {number}: expected 'key: value'")
            key = _unquote(content[:colon], f"{where}: line {number}")
            if key in out:
                raise YamlError(f"{where}: line {number}: the key {key!r} appears twice")
            rest = content[colon + 1:].strip()
            pos[0] += 1
            out[key] = _unquote(rest, f"{where}: line {number}") if rest else child(indent, True)
        return out

    if not lines:
        return None
    result = block(lines[0][1])
    if pos[0] != len(lines):
        raise YamlError(f"{where}: line {lines[pos[0]][0]}: unexpected indentation")
    return result


# -------------------------------------------------------------------------- bag
def _file_number(name):
    match = re.search(r"_(\d+)\.db3$", name)
    return (int(match.group(1)) if match else -1, name)


def _connect_read_only(path):
    return sqlite3.connect(f"file:{urllib.parse.quote(os.path.abspath(path))}?mode=ro", uri=True)


class Bag:
    def __init__(self, directory):
        self.directory = directory
        if not os.path.isdir(directory):
            raise FileNotFoundError(f"bag {directory}: not a directory")
        yaml_path = os.path.join(directory, "metadata.yaml")
        self.metadata = None
        self.info = None
        names = []
        if os.path.exists(yaml_path):
            with open(yaml_path, encoding="utf-8") as f:
                self.metadata = parse_yaml(f.read(), yaml_path)
            self.info = self.metadata["rosbag2_bagfile_information"]
            names = list(self.info.get("relative_file_paths") or [])
        found = sorted((n for n in os.listdir(directory) if n.endswith(".db3")), key=_file_number)
        names += [n for n in found if n not in names]
        if not names:
            raise FileNotFoundError(f"bag {directory}: no metadata.yaml and no .db3 file")
        self.files = names
        self._connections = []
        self.topics = {}
        self.file_topics = []  # per file: {id: topic dict}
        for name in names:
            db = _connect_read_only(os.path.join(directory, name))
            columns = [row[1] for row in db.execute("PRAGMA table_info(topics)")]
            qos = "offered_qos_profiles" if "offered_qos_profiles" in columns else "''"
            ids = {}
            for topic_id, topic, type_name, fmt, profiles in db.execute(
                    f"SELECT id, name, type, serialization_format, {qos} FROM topics ORDER BY id"):
                entry = {"name": topic, "type": type_name, "serialization_format": fmt,
                         "offered_qos_profiles": profiles}
                self.topics.setdefault(topic, entry)
                ids[topic_id] = entry
            self._connections.append(db)
            self.file_topics.append(ids)

    def close(self):
        for db in self._connections:
            db.close()
        self._connections = []

    def __enter__(self):
        return self

    def __exit__(self, *_):
        self.close()

    def raw_messages(self, topic=None):
        """(topic name, type, timestamp ns, CDR bytes) of every file, merged in timestamp order."""
        wanted = None if topic is None else ({topic} if isinstance(topic, str) else set(topic))

        def rows(index):
            ids = self.file_topics[index]
            chosen = [i for i, t in ids.items() if wanted is None or t["name"] in wanted]
            if not chosen:
                return
            query = (f"SELECT timestamp, id, topic_id, data FROM messages WHERE topic_id IN "
                     f"({','.join(str(i) for i in chosen)}) ORDER BY timestamp, id")
            for timestamp, row_id, topic_id, data in self._connections[index].execute(query):
                yield (timestamp, index, row_id), ids[topic_id], bytes(data)

        for (timestamp, _, _), entry, data in heapq.merge(*(rows(i) for i in range(len(self.files))),
                                                           key=lambda r: r[0]):
            yield entry["name"], entry["type"], timestamp, data

    def messages(self, topic=None):
        """(topic name, type, timestamp ns, decoded message dict) in timestamp order."""
        for name, type_name, timestamp, data in self.raw_messages(topic):
            try:
                yield name, type_name, timestamp, decode(type_name, data)
            except CdrError as error:
                raise CdrError(f"{self.directory}: {name} at {timestamp}: {error}") from None


def open_bag(directory):
    return Bag(directory)


def check_metadata(directory, killed=False):
    """Asserts what `ros2 bag info` (Humble) needs of metadata.yaml and that it agrees
    with the .db3 files; returns the rosbag2_bagfile_information dict.

    killed=True: the writer was killed, and the kill may have come between a
    commit of the .db3 file and the rewrite of metadata.yaml that follows it
    (about a millisecond in every commit): the files may then hold more than
    metadata.yaml counts, never less."""
    where = os.path.join(directory, "metadata.yaml")
    assert os.path.isfile(where), f"{where}: missing"
    with open(where, encoding="utf-8") as f:
        document = parse_yaml(f.read(), where)
    assert isinstance(document, dict) and "rosbag2_bagfile_information" in document, \
        f"{where}: no rosbag2_bagfile_information"
    info = document["rosbag2_bagfile_information"]
    for key in ("version", "storage_identifier", "relative_file_paths", "duration", "starting_time",
                "message_count", "topics_with_message_count", "compression_format", "compression_mode", "files"):
        assert key in info, f"{where}: {key} missing"
    assert info["version"] == 5, f"{where}: version {info['version']!r}, not 5"
    assert info["storage_identifier"] == "sqlite3", f"{where}: storage_identifier {info['storage_identifier']!r}"
    assert info["compression_format"] == "" and info["compression_mode"] == "", f"{where}: compressed?"
    paths = info["relative_file_paths"]
    assert isinstance(paths, list) and paths, f"{where}: relative_file_paths empty"
    counts, per_file, first, last = {}, {}, None, None
    for path in paths:
        full = os.path.join(directory, path)
        assert os.path.isfile(full), f"{where}: {path} listed but missing"
        db = _connect_read_only(full)
        try:
            names = dict(db.execute("SELECT id, name FROM topics"))
            rows = list(db.execute("SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages "
                                   "GROUP BY topic_id"))
        finally:
            db.close()
        file_count, file_first, file_last = 0, None, None
        for topic_id, count, lo, hi in rows:
            assert topic_id in names, f"{path}: messages of topic id {topic_id}, which is not in its topics table"
            counts[names[topic_id]] = counts.get(names[topic_id], 0) + count
            file_count += count
            file_first = lo if file_first is None else min(file_first, lo)
            file_last = hi if file_last is None else max(file_last, hi)
        per_file[path] = (file_count, file_first, file_last)
        if file_first is not None:
            first = file_first if first is None else min(first, file_first)
            last = file_last if last is None else max(last, file_last)
    total = sum(counts.values())

    def agrees(claimed, held):  # what metadata.yaml says against what the files hold
        return claimed == held or (killed and claimed is not None and claimed <= held)
    lagging = killed and info["message_count"] != total
    assert agrees(info["message_count"], total), \
        f"{where}: message_count {info['message_count']}, the files hold {total}"
    listed = {}
    for entry in info["topics_with_message_count"] or []:
        meta = entry["topic_metadata"]
        name = meta.get("name")
        assert name, f"{where}: a topic without a name"
        assert meta.get("type"), f"{where}: {name} has no type"
        assert meta.get("serialization_format") == "cdr", f"{where}: {name}: serialization_format " \
                                                          f"{meta.get('serialization_format')!r}"
        assert "offered_qos_profiles" in meta, f"{where}: {name}: offered_qos_profiles missing"
        assert name not in listed, f"{where}: {name} listed twice"
        listed[name] = entry["message_count"]
    for name, count in counts.items():
        assert agrees(listed.get(name), count) or (killed and name not in listed), \
            f"{where}: {name}: message_count {listed.get(name)}, the files hold {count}"
    for name, count in listed.items():
        assert agrees(count, counts.get(name, 0)), f"{where}: {name}: message_count {count}, the files hold " \
                                                   f"{counts.get(name, 0)}"
    if lagging:
        start = info["starting_time"]["nanoseconds_since_epoch"]
        if info["message_count"]:
            assert first <= start and start + info["duration"]["nanoseconds"] <= last, \
                f"{where}: starting_time/duration outside the files' messages"
    elif total:
        assert info["starting_time"]["nanoseconds_since_epoch"] == first, \
            f"{where}: starting_time {info['starting_time']['nanoseconds_since_epoch']}, first message {first}"
        assert info["duration"]["nanoseconds"] == last - first, \
            f"{where}: duration {info['duration']['nanoseconds']}, last - first = {last - first}"
    files = info["files"] or []
    assert [f["path"] for f in files] == paths, f"{where}: files {[f['path'] for f in files]} != {paths}"
    for entry in files:
        count, lo, hi = per_file[entry["path"]]
        assert agrees(entry["message_count"], count), \
            f"{where}: {entry['path']}: message_count {entry['message_count']}, it holds {count}"
        if count and entry["message_count"] == count:
            assert entry["starting_time"]["nanoseconds_since_epoch"] == lo, f"{where}: {entry['path']}: starting_time"
            assert entry["duration"]["nanoseconds"] == hi - lo, f"{where}: {entry['path']}: duration"
    return info
