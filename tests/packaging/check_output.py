"""What the AppImage checks print: one line per finding, and a failure that ends the test."""
import sys

NAME = "appimage"


def fail(message):
    print(f"{NAME}: FAIL: {message}", flush=True)
    sys.exit(1)


def say(message):
    print(f"{NAME}: {message}", flush=True)
