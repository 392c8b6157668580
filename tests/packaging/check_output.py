"""What the AppImage checks print: one line per finding, and a failure that ends
the test (dds_processes.fail, under this test's name)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "integration"))
import dds_processes  # noqa: E402

NAME = "appimage"


def fail(message):
    dds_processes.fail(NAME, message)


def say(message):
    print(f"{NAME}: {message}", flush=True)
