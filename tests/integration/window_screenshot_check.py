"""The demo's window as a person sees it (lapsurgie-console --demo
--screenshot): on the cart's 1920×1080 screen with a GOOVIS-size HMD
(3840×1080, full side by side) beside it, and on a 1366×768 laptop alone,
Qt's offscreen platform with those screens. Once both arms are engaged the
console writes window.png, hmd.png and window.json (docs/gui.md); this
checks that the window fills its screen, nothing in it is cut off, squeezed
or off screen, the plots have a third of the centre, the arm columns show
ENGAGED in large letters, and both instruments are plainly in the endoscope
picture (metal-grey pixels in the left and the right part of each eye).
The PNGs stay in the test-artifacts directory for a reviewer."""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

import png_image
from dds_processes import fail

NAME = "window_screenshot"
SCREENS = {
    "cart": [{"name": "cart-1920x1080", "x": 0, "y": 0, "width": 1920, "height": 1080},
             {"name": "hmd-3840x1080", "x": 1920, "y": 0, "width": 3840, "height": 1080}],
    "laptop": [{"name": "laptop-1366x768", "x": 0, "y": 0, "width": 1366, "height": 768}],
}
# An instrument is metal grey: no chroma, mid luminance (the endoscope's
# renderer: core/include/lapsurgie/sim/endoscope_renderer.hpp).
GREY_CHROMA = 14
GREY_LUMA = (45, 215)
MIN_INSTRUMENT_SHARE = 0.004  # of the part of the eye it enters from


def is_grey(rgb):
    r, g, b = rgb
    return max(r, g, b) - min(r, g, b) <= GREY_CHROMA and GREY_LUMA[0] <= (r + g + b) // 3 <= GREY_LUMA[1]


def instrument_pixels(image, rect, x0, x1):
    """Grey pixels in columns [x0, x1) of rect (fractions of its width),
    below the stamp strip and above the bottom edge, every second pixel."""
    left, top, width, height = rect
    count = total = 0
    for y in range(top + height // 12, top + height - 2, 2):
        for x in range(left + int(x0 * width), left + int(x1 * width), 2):
            total += 1
            count += is_grey(image.rgb(x, y))
    return count, total


def check_picture(window_png, view, label):
    """view: the preview's picture area in the window (x, y, w, h), both eyes side by side."""
    image = png_image.read(window_png, max_rows=view["y"] + view["height"] + 1)
    # Each eye is fitted into its half at 16:9 and centred (letterboxed).
    half = view["width"] // 2
    eye_width, eye_height = min(half, view["height"] * 16 // 9), min(view["height"], half * 9 // 16)
    top = view["y"] + (view["height"] - eye_height) // 2
    for eye, x in (("left eye", view["x"]), ("right eye", view["x"] + half)):
        rect = (x + (half - eye_width) // 2, top, eye_width, eye_height)
        for arm, (x0, x1) in (("left", (0.0, 0.4)), ("right", (0.6, 1.0))):
            count, total = instrument_pixels(image, rect, x0, x1)
            share = count / max(total, 1)
            if share < MIN_INSTRUMENT_SHARE:
                fail(NAME, f"{label}: the {arm} instrument is not plainly in the {eye}: {count} of {total} "
                           f"sampled pixels are instrument grey ({100 * share:.2f} %, want ≥ {100 * MIN_INSTRUMENT_SHARE:.1f} %)")
            print(f"{NAME}: {label}: {eye}: {arm} instrument {100 * share:.1f} % of its side")


def run(console, layout, seconds, artifacts):
    workdir = tempfile.mkdtemp(prefix=f"lapsurgie-shot-{layout}-")
    screens_file = os.path.join(workdir, "screens.json")
    with open(screens_file, "w") as f:
        json.dump({"screens": [dict(s, logicalDpi=96, logicalBaseDpi=96, dpr=1) for s in SCREENS[layout]]}, f)
    shots = os.path.join(workdir, "shots")
    env = dict(os.environ, QT_QPA_PLATFORM=f"offscreen:configfile={screens_file}",
               XDG_CONFIG_HOME=os.path.join(workdir, "xdg"))
    command = [console, "--demo", "--quit-after", str(seconds), "--screenshot", shots]
    done = subprocess.run(command, capture_output=True, text=True, env=env, timeout=seconds + 90)
    if done.returncode != 0:
        fail(NAME, f"{layout}: {' '.join(command)} exited {done.returncode}\n{done.stderr[-3000:]}")
    with open(os.path.join(shots, "window.json")) as f:
        shown = json.load(f)
    os.makedirs(artifacts, exist_ok=True)
    for name in shown["images"]:
        shutil.copy(os.path.join(shots, name), os.path.join(artifacts, f"{layout}-{name}"))
    return shown, shots


def check(shown, shots, layout):
    label = f"{layout} {SCREENS[layout][0]['width']}x{SCREENS[layout][0]['height']}"
    if shown["why"] != "both arms engaged":
        fail(NAME, f"{label}: the screenshot was taken because {shown['why']}")
    if shown["findings"]:
        fail(NAME, f"{label}: what a person would see wrong:\n" +
             "\n".join(f"  {f['widget']}: {f['rule']}: {f['detail']}" for f in shown["findings"]))
    screen, window = shown["screen"]["available"], shown["window"]["geometry"]
    if not shown["window"]["maximized"] or window["width"] < screen["width"] or window["height"] < screen["height"]:
        fail(NAME, f"{label}: the window does not fill its screen: {shown['window']} on {screen}")
    parts = shown["parts"]
    for side in ("left", "right"):
        state = parts.get(f"{side}ArmState")
        if not state or state["text"] != "ENGAGED" or not state["visible"] or state["pixel_height"] < 30:
            fail(NAME, f"{label}: the {side} arm column does not show ENGAGED large: {state}")
    centre, plots = parts["centreSplitter"]["height"], parts["plotsPanel"]["height"]
    if 3 * plots < centre:
        fail(NAME, f"{label}: the plots are {plots} px of a {centre} px centre")
    view = parts["videoView"]
    check_picture(os.path.join(shots, "window.png"), view, label)
    print(f"{NAME}: {label}: window {window['width']}x{window['height']}, nothing cut off, plots {plots} of "
          f"{centre} px, picture {view['width']}x{view['height']}")
    if layout == "cart":
        hmd = shown.get("hmd")
        if not hmd or "hmd.png" not in shown["images"]:
            fail(NAME, f"{label}: no HMD window on the second screen: {shown.get('hmd')}")
        geometry = hmd["geometry"]
        if geometry["width"] != 3840 or geometry["height"] != 1080:
            fail(NAME, f"{label}: the HMD window is {geometry}, not the HMD screen")
        check_picture(os.path.join(shots, "hmd.png"), {"x": 0, "y": 0, "width": 3840, "height": 1080}, "HMD")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--console", required=True)
    parser.add_argument("--artifacts", required=True)
    parser.add_argument("--seconds", type=float, default=20.0)
    args = parser.parse_args()
    for layout in ("cart", "laptop"):
        shown, shots = run(args.console, layout, args.seconds, args.artifacts)
        check(shown, shots, layout)
    print(f"{NAME}: screenshots in {args.artifacts}")
    print(f"{NAME}: PASS")


if __name__ == "__main__":
    sys.exit(main())
