#!/usr/bin/python3
"""Writes dict/<target>.dict for the JSON targets: JSON's own tokens and every
key and string value the target's seed corpus uses (README.md "Dictionaries")."""
import json
import pathlib

HERE = pathlib.Path(__file__).resolve().parent
JSON_TARGETS = ["console_config", "instrument_profile", "trainer_box", "boards", "calibration_files",
                "calibration_inputs", "stereo_camera", "kin_lines", "replay_lines"]
JSON_TOKENS = ['{', '}', '[', ']', ':', ',', '"', 'true', 'false', 'null', '-0', '1e308', '-1e-308', '0.5',
               '"NaN"', '"\\u0000"', '"\\ud800"', '1e400', '18446744073709551616', '-9223372036854775809']


def strings(value, out):
    if isinstance(value, dict):
        for key, item in value.items():
            out.add('"%s"' % key)
            strings(item, out)
    elif isinstance(value, list):
        for item in value:
            strings(item, out)
    elif isinstance(value, str) and len(value) < 40:
        out.add(json.dumps(value))


def documents(data):
    text = data.decode("utf-8", "replace")
    if text[:1] not in "{[":
        text = text[1:]  # the dispatch byte
    for part in text.replace("\0", "\n").split("\n") if text.count("\n{") else [text.replace("\0", "")]:
        try:
            yield json.loads(part)
        except ValueError:
            pass


def escape(token):
    """libFuzzer's dictionary escapes: backslash, quote and hex for other bytes outside printable ASCII."""
    out = []
    for byte in token.encode("utf-8"):
        c = chr(byte)
        if c in '\\"':
            out.append("\\" + c)
        elif 0x20 <= byte < 0x7f:
            out.append(c)
        else:
            out.append("\\x%02X" % byte)
    return "".join(out)


def main():
    for target in JSON_TARGETS:
        found = set()
        for seed in sorted((HERE / "corpus" / target).glob("seed-*")):
            for document in documents(seed.read_bytes()):
                strings(document, found)
        lines = ['"%s"' % escape(t) for t in JSON_TOKENS] + ['"%s"' % escape(t) for t in sorted(found)]
        (HERE / "dict" / (target + ".dict")).write_text("# JSON tokens and the seeds' keys (make_dicts.py)\n" +
                                                        "\n".join(lines) + "\n")
    csv = ["participant", "group", "platform", "trial", "official", "time_s", "failed_pickup", "stretch_pegs",
           "stretch_handoff", "drop", "collision", "straw", "mental", "physical", "accuracy", "feedback",
           "overall", "novice", "surgeon", "Humanoid", "dVRK", "Manual", ",", "\"", "\"\"", "\r\n", "\n",
           "\ufeff", "1e308", "-0", "nan", "inf"]
    (HERE / "dict" / "study_csv.dict").write_text("# the study CSV columns and values (make_dicts.py)\n" +
                                                  "\n".join('"%s"' % escape(t) for t in csv) + "\n")


main()
