#!/usr/bin/env python3
"""The 3D viewer page in a real browser (headless Debian chromium, software WebGL).

    python3 tests/view/test_view.py RUN_DIR PAGE

RUN_DIR holds the run's timeseries.csv, PAGE the page `exofmu view` wrote of it. Checks:
1. the poses the page computed (window.exofmuView, dumped into the DOM through `#fk=...`) at
   several times, against exo_rigid's forward kinematics (the `forward_kinematics` example) of the
   q and x_d rows of the CSV: every link's position to 1e-9 m, rotation to 1e-9;
   and, so that the check can fail, the same poses against the arm with joint 1 not reversed;
2. screenshots at t = 0 and t = 1 s: not blank (the 3D area has many colours), and different where
   the arm moved (around the end effector's drawn position at t = 0).
Python standard library only; prints `N passed, N failed`.
"""

import csv
import html
import json
import os
import re
import struct
import subprocess
import sys
import tempfile
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ARM = "models/arms/puma560-5dof-paper.toml"
ARM_UNREVERSED = "models/arms/puma560-5dof-armstrong.toml"
TIMES_S = [0.0, 0.001, 0.003, 0.0105, 0.05, 0.5, 1.0, 2.5, 7.3, 10.0]
TOLERANCE_M = 1e-9
WINDOW = (1280, 720)
# The page's own size (#frame=): the same layout in the screenshot and in --dump-dom, whose
# viewport is smaller than the window.
FRAME = "1280x540"

results = []


def check(name, ok, detail):
    results.append(ok)
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {detail}")


def chromium(url, *extra, budget_ms=10000):
    if not shutil_which("chromium"):
        raise SystemExit("error: `chromium` is not installed: run `bash tests/view/install.sh`")
    profile = tempfile.mkdtemp(prefix="exofmu-chromium-")
    cmd = [
        "chromium", "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
        "--no-first-run", "--disable-background-networking", "--disable-component-update",
        "--disable-sync", f"--user-data-dir={profile}",
        # Software WebGL: without a GPU the canvas is blank otherwise.
        "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        f"--virtual-time-budget={budget_ms}", "--hide-scrollbars",
        f"--window-size={WINDOW[0]},{WINDOW[1]}", *extra, url,
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if done.returncode != 0:
        raise SystemExit(f"error: chromium exited {done.returncode}: {done.stderr[-2000:]}")
    return done.stdout


def shutil_which(name):
    import shutil
    return shutil.which(name)


def page_url(page, fragment):
    return "file://" + os.path.abspath(page) + "#" + fragment


def read_csv(run_dir):
    with open(os.path.join(run_dir, "timeseries.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    by_t = {float(r["t_s"]): r for r in rows}
    return by_t


def exo_rigid_fk(arm, configurations):
    text = "".join(",".join(repr(x) for x in q) + "\n" for q in configurations)
    done = subprocess.run(
        ["cargo", "run", "--release", "--locked", "-q", "-p", "exo_rigid",
         "--example", "forward_kinematics", "--", arm],
        input=text, capture_output=True, text=True, cwd=ROOT, check=True)
    return [json.loads(line) for line in done.stdout.splitlines()]


def max_errors(page_links, truth_links):
    dp = dr = 0.0
    for a, b in zip(page_links, truth_links, strict=True):
        assert a["link"] == b["link"], (a["link"], b["link"])
        dp = max(dp, max(abs(x - y) for x, y in zip(a["p"], b["p"], strict=True)))
        dr = max(dr, max(abs(x - y) for x, y in zip(a["R"], b["R"], strict=True)))
    return dp, dr


def test_forward_kinematics(run_dir, page):
    dom = chromium(page_url(page, "fk=" + ",".join(map(repr, TIMES_S))), "--dump-dom")
    m = re.search(r'<pre id="fk-dump">(.*?)</pre>', dom, re.S)
    dumped = json.loads(html.unescape(m.group(1))) if m and m.group(1).strip() else None
    check("page exposes its poses", dumped is not None and len(dumped) == len(TIMES_S),
          f"{0 if dumped is None else len(dumped)} of {len(TIMES_S)} times dumped")
    if not dumped:
        return
    by_t = read_csv(run_dir)
    times = sorted(by_t)
    joints = range(1, 6)
    qs, refs = [], []
    for d in dumped:
        # The page holds the last kept sample at or before the time asked (zero-order hold).
        t = d["t_s"]
        if t not in by_t or t > d["t_requested"] + 1e-12:
            check(f"sample at t = {d['t_requested']}", False, f"page used t = {t}, not a CSV row")
            return
        row = by_t[t]
        qs.append([float(row[f"q_rad_{j}"]) for j in joints])
        refs.append([float(row[f"q_ref_rad_{j}"]) for j in joints])
    later = [t for t in times if t <= TIMES_S[-1]]
    check("times used", all(abs(d["t_s"] - d["t_requested"]) <= 0.0051 for d in dumped)
          and dumped[-1]["t_s"] == later[-1],
          ", ".join(f"{d['t_requested']}→{d['t_s']}" for d in dumped))
    truth_q = exo_rigid_fk(ARM, qs)
    truth_ref = exo_rigid_fk(ARM, refs)
    dp = dr = 0.0
    for d, tq, tr in zip(dumped, truth_q, truth_ref, strict=True):
        for page_links, truth in ((d["q"], tq), (d["ref"], tr)):
            p, r = max_errors(page_links, truth)
            dp, dr = max(dp, p), max(dr, r)
        # The end-effector path point is the last link's position.
        p, _ = max_errors([{"link": "ee", "p": d["path_q"], "R": [0] * 9}],
                          [{"link": "ee", "p": tq[-1]["p"], "R": [0] * 9}])
        dp = max(dp, p)
    check("FK against exo_rigid", dp <= TOLERANCE_M and dr <= TOLERANCE_M,
          f"max |Δp| = {dp:.3e} m, max |ΔR| = {dr:.3e} over {len(dumped)} times × 2 poses × "
          f"{len(truth_q[0])} links (tolerance {TOLERANCE_M:g})")
    wrong = exo_rigid_fk(ARM_UNREVERSED, qs)
    dw = max(max_errors(d["q"], w)[0] for d, w in zip(dumped, wrong, strict=True))
    check("the check can fail", dw > 1e-3,
          f"same poses against joint 1 not reversed ({ARM_UNREVERSED}): max |Δp| = {dw:.3e} m")


def read_png(path):
    """RGB(A) 8-bit non-interlaced PNG → (width, height, channels, rows of bytes)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
    w, h, depth, colour, _, _, interlace = header
    channels = {2: 3, 6: 4}.get(colour)
    assert depth == 8 and channels and interlace == 0, f"{path}: unsupported PNG {header}"
    raw = zlib.decompress(idat)
    stride = w * channels
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, channels, rows


def pixels(img, box):
    w, h, ch, rows = img
    x0, y0, x1, y1 = (max(0, int(box[0])), max(0, int(box[1])),
                      min(w, int(box[2])), min(h, int(box[3])))
    return [tuple(rows[y][x * ch:x * ch + 3]) for y in range(y0, y1) for x in range(x0, x1)]


def test_screenshots(page, out_dir):
    shots, screens = {}, {}
    for t in ("0", "1"):
        path = os.path.join(out_dir, f"view-t{t}.png")
        fragment = f"t={t}&span=1&frame={FRAME}"
        chromium(page_url(page, fragment), f"--screenshot={path}")
        shots[t] = read_png(path)
        dom = chromium(page_url(page, fragment), "--dump-dom")
        m = re.search(r'data-screen="([^"]*)"', dom)
        screens[t] = json.loads(html.unescape(m.group(1))) if m else None
    check("page drew its scene", all(screens.values()),
          "render.js ran (three.js imported, WebGL context)" if all(screens.values())
          else "no data-screen: the 3D scene was not drawn")
    if not all(screens.values()):
        return
    x, y, w, h = screens["0"]["scene"]
    scene_box = (x, y, x + w, y + h)
    for t, img in shots.items():
        px = pixels(img, scene_box)
        colours = len(set(px))
        check(f"screenshot t = {t} s not blank", colours > 500,
              f"{colours} distinct colours in the 3D area ({w:.0f}×{h:.0f} px)")
    a, b = pixels(shots["0"], scene_box), pixels(shots["1"], scene_box)
    changed = sum(1 for p, q in zip(a, b) if sum(abs(u - v) for u, v in zip(p, q)) > 30)
    check("3D area changed between t = 0 and 1 s", changed > 0.01 * len(a),
          f"{changed} of {len(a)} px ({100 * changed / len(a):.1f} %)")
    ex, ey = screens["0"]["ee"]
    moved = ((screens["1"]["ee"][0] - ex) ** 2 + (screens["1"]["ee"][1] - ey) ** 2) ** 0.5
    patch = (ex - 12, ey - 12, ex + 12, ey + 12)
    pa, pb = pixels(shots["0"], patch), pixels(shots["1"], patch)
    diff = sum(sum(abs(u - v) for u, v in zip(p, q)) for p, q in zip(pa, pb)) / (3 * max(1, len(pa)))
    check("pixels differ where the end effector was at t = 0", moved > 24 and diff > 10,
          f"end effector drawn {moved:.0f} px away at t = 1 s; mean |Δ| {diff:.1f}/255 in the "
          f"25×25 px patch at ({ex:.0f}, {ey:.0f})")


def test_playing(page):
    """The clock that play drives: 20 steps of 50 ms of wall time at 1×, 20 times slower while
    t < 0.1 s with slow motion on (the default), at full speed with it off."""
    expected = {"slow": 20 * 0.050 * 0.05, "normal": 20 * 0.050}
    clocks = {}
    for name, fragment in (("slow", "advance=20,50"), ("normal", "advance=20,50&slow=0")):
        dom = chromium(page_url(page, fragment), "--dump-dom")
        m = re.search(r'data-time="([^"]+)"', dom)
        clocks[name] = float(m.group(1)) if m else None
    ok = all(clocks[k] is not None and abs(clocks[k] - expected[k]) < 1e-9 for k in expected)
    check("play's clock and slow motion", ok,
          f"after 20 × 50 ms: t = {clocks['slow']} s with slow motion (expected {expected['slow']:g}), "
          f"{clocks['normal']} s without (expected {expected['normal']:g})")


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    run_dir, page = sys.argv[1], sys.argv[2]
    if not os.path.isfile(page):
        raise SystemExit(f"error: no page {page}: write it with `exofmu view {run_dir}`")
    test_forward_kinematics(run_dir, page)
    test_screenshots(page, os.path.dirname(os.path.abspath(page)))
    test_playing(page)
    failed = results.count(False)
    print(f"{len(results) - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
