#!/usr/bin/python3
"""Plots an auv-homing telemetry log (CSV) as PNGs like the paper's Figs. 4-6.

usage: scripts/plot-telemetry.py FILE.csv OUTDIR [--standoff M] [--collision-threshold N] [--title T]

The CSV is what TelemetryWriter writes (app/auv_homing/telemetry.hpp): a header row naming
each column with its unit, one row per controller step, "nan" for "no value". Writes to OUTDIR:
  overview.png         range, yaw, depth, state, landmarks and collision ADC on one time axis
  range.png            estimated (and, simulated, true) range, with the stand-off (Fig. 4)
  yaw.png              heading and demanded heading (Fig. 5)
  depth.png            depth and demanded depth
  state.png            the controller's state over time (SEARCH ... SAFE)
  landmarks.png        landmarks detected in the frame behind each step
  collision.png        the frontal collision sensor's ADC value and its threshold (Fig. 6)
  target_position.png  the target centre in the vehicle frame, x / y / z (estimate, truth)
  thrusters.png        thruster commands
  latency.png          frame capture -> thruster command latency
Needs python3-matplotlib (scripts/install-deps.sh installs it), hence /usr/bin/python3: the
interpreter Debian's packages are installed for (not a pyenv or venv python3 found first). Exit status 2 on a bad log.
"""

import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display: files only
import matplotlib.pyplot as plt  # noqa: E402

# The controller's states in control::HomingState order (state_id).
STATES = ["SEARCH", "ALIGN", "HOME", "DOCKED", "LOST", "SAFE"]
STATE_COLOURS = {
    "SEARCH": "#d9d9d9",
    "ALIGN": "#fee391",
    "HOME": "#a1d99b",
    "DOCKED": "#9ecae1",
    "LOST": "#fdae6b",
    "SAFE": "#fc9272",
}
REQUIRED = [
    "t_s", "state", "yaw_rad", "yaw_demand_rad", "depth_m", "depth_demand_m", "range_m",
    "target_x_m", "target_y_m", "target_z_m", "landmarks", "collision_adc", "latency_ms",
]


class BadLog(Exception):
    pass


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_log(path):
    """Columns by name: floats, except 'state' (names)."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise BadLog(f"{path}: empty file (no header)")
        missing = [c for c in REQUIRED if c not in header]
        if missing:
            raise BadLog(f"{path}: not a telemetry log, missing columns: {', '.join(missing)}")
        cols = {name: [] for name in header}
        for line_no, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != len(header):
                raise BadLog(f"{path}:{line_no}: {len(row)} cells, the header has {len(header)}")
            for name, cell in zip(header, row):
                cols[name].append(cell if name == "state" else number(cell))
    if not cols["t_s"]:
        raise BadLog(f"{path}: no rows")
    return cols


def degrees(values):
    return [math.degrees(v) for v in values]


def unwrap_deg(values):
    """Removes the 360-degree jumps of a heading, so a spin plots as a ramp (NaN kept)."""
    out, offset, last = [], 0.0, None
    for v in values:
        if math.isnan(v):
            out.append(v)
            continue
        if last is not None:
            step = v - last
            if step > 180.0:
                offset -= 360.0
            elif step < -180.0:
                offset += 360.0
        last = v
        out.append(v + offset)
    return out


def state_spans(t, states):
    """[(t_start, t_end, state)] of the runs of equal state."""
    spans, start = [], 0
    for i in range(1, len(states) + 1):
        if i == len(states) or states[i] != states[start]:
            end = t[i] if i < len(states) else t[-1]
            spans.append((t[start], end, states[start]))
            start = i
    return spans


def shade_states(ax, spans):
    for t0, t1, s in spans:
        ax.axvspan(t0, t1, color=STATE_COLOURS.get(s, "#ffffff"), alpha=0.35, lw=0)


def has_values(values):
    return any(not math.isnan(v) for v in values)


def plot_range(ax, log, args, spans):
    t = log["t_s"]
    shade_states(ax, spans)
    ax.plot(t, log["range_m"], label="estimated range", color="C0")
    if "true_range_m" in log and has_values(log["true_range_m"]):
        ax.plot(t, log["true_range_m"], label="true range", color="k", ls="--", lw=0.8)
    if args.standoff is not None:
        ax.axhline(args.standoff, color="C3", ls=":", label=f"stand-off {args.standoff:g} m")
    ax.set_ylabel("range (m)")
    ax.legend(loc="upper right", fontsize="small")


def plot_yaw(ax, log, spans):
    t = log["t_s"]
    shade_states(ax, spans)
    ax.plot(t, unwrap_deg(degrees(log["yaw_rad"])), label="yaw", color="C0")
    ax.plot(t, unwrap_deg(degrees(log["yaw_demand_rad"])), label="demanded yaw", color="C1",
            ls="--")
    ax.set_ylabel("yaw (deg)")
    ax.legend(loc="upper right", fontsize="small")


def plot_depth(ax, log, spans):
    t = log["t_s"]
    shade_states(ax, spans)
    ax.plot(t, log["depth_m"], label="depth", color="C0")
    ax.plot(t, log["depth_demand_m"], label="demanded depth", color="C1", ls="--")
    ax.invert_yaxis()  # down is down
    ax.set_ylabel("depth (m)")
    ax.legend(loc="upper right", fontsize="small")


def plot_state(ax, log):
    t = log["t_s"]
    levels = [STATES.index(s) if s in STATES else -1 for s in log["state"]]
    ax.step(t, levels, where="post", color="C0")
    ax.set_yticks(range(len(STATES)))
    ax.set_yticklabels(STATES)
    ax.set_ylim(-0.5, len(STATES) - 0.5)
    ax.set_ylabel("state")


def plot_landmarks(ax, log, spans):
    shade_states(ax, spans)
    ax.step(log["t_s"], log["landmarks"], where="post", color="C2")
    ax.set_ylim(-0.2, max(3.5, max(v for v in log["landmarks"] if not math.isnan(v)) + 0.5))
    ax.set_ylabel("landmarks seen")


def plot_collision(ax, log, args, spans):
    shade_states(ax, spans)
    ax.plot(log["t_s"], log["collision_adc"], color="C4", label="collision ADC")
    ax.axhline(args.collision_threshold, color="C3", ls=":",
               label=f"threshold {args.collision_threshold:g}")
    ax.set_ylabel("collision ADC")
    ax.legend(loc="upper left", fontsize="small")


def save(fig, outdir, name, written):
    path = os.path.join(outdir, name)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    written.append(path)


def single(title, xlabel="time (s)"):
    fig, ax = plt.subplots(figsize=(10, 4), constrained_layout=True)
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.grid(True, alpha=0.3)
    return fig, ax


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("csv", help="telemetry log (CSV) written by auv-homing")
    p.add_argument("outdir", help="folder for the PNGs (created if missing)")
    p.add_argument("--standoff", type=float, default=None,
                   help="stand-off distance to draw on the range plot (m)")
    p.add_argument("--collision-threshold", type=float, default=300.0,
                   help="collision ADC threshold to draw (default 300, the paper's)")
    p.add_argument("--title", default=None, help="title of the overview (default: the file)")
    args = p.parse_args(argv)

    try:
        log = read_log(args.csv)
    except (OSError, BadLog) as e:
        print(f"plot-telemetry: {e}", file=sys.stderr)
        return 2
    os.makedirs(args.outdir, exist_ok=True)
    t = log["t_s"]
    spans = state_spans(t, log["state"])
    written = []

    fig, axes = plt.subplots(6, 1, figsize=(11, 14), sharex=True, constrained_layout=True)
    fig.suptitle(args.title or os.path.basename(args.csv))
    plot_range(axes[0], log, args, spans)
    plot_yaw(axes[1], log, spans)
    plot_depth(axes[2], log, spans)
    plot_state(axes[3], log)
    plot_landmarks(axes[4], log, spans)
    plot_collision(axes[5], log, args, spans)
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time (s)")
    save(fig, args.outdir, "overview.png", written)

    for name, title, draw in [
        ("range.png", "Range to the target", lambda ax: plot_range(ax, log, args, spans)),
        ("yaw.png", "Yaw and demanded yaw", lambda ax: plot_yaw(ax, log, spans)),
        ("depth.png", "Depth and demanded depth", lambda ax: plot_depth(ax, log, spans)),
        ("state.png", "Controller state", lambda ax: plot_state(ax, log)),
        ("landmarks.png", "Landmarks seen", lambda ax: plot_landmarks(ax, log, spans)),
        ("collision.png", "Frontal collision sensor",
         lambda ax: plot_collision(ax, log, args, spans)),
    ]:
        fig, ax = single(title)
        draw(ax)
        save(fig, args.outdir, name, written)

    # The target in the vehicle frame (Fig. 5 shows the lateral estimate following the target).
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True, constrained_layout=True)
    fig.suptitle("Target centre in the vehicle frame (x forward, y right, z down)")
    for ax, axis in zip(axes, "xyz"):
        shade_states(ax, spans)
        ax.plot(t, log[f"target_{axis}_m"], label="estimate", color="C0")
        true_col = f"true_target_{axis}_m"
        if true_col in log and has_values(log[true_col]):
            ax.plot(t, log[true_col], label="truth", color="k", ls="--", lw=0.8)
        ax.set_ylabel(f"{axis} (m)")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize="small")
    axes[-1].set_xlabel("time (s)")
    save(fig, args.outdir, "target_position.png", written)

    fig, ax = single("Thruster commands")
    thrusters = sorted((c for c in log if c.startswith("thruster_") and c.endswith("_cmd")),
                       key=lambda c: int(c.split("_")[1]))
    for c in thrusters:
        ax.plot(t, log[c], label=c.replace("_cmd", ""), lw=0.8)
    ax.set_ylim(-1.05, 1.05)
    ax.set_ylabel("command")
    if thrusters:
        ax.legend(loc="upper right", fontsize="small", ncol=4)
    save(fig, args.outdir, "thrusters.png", written)

    fig, ax = single("Latency: frame capture to thruster command")
    ax.plot(t, log["latency_ms"], ".", ms=2, color="C5")
    ax.set_ylabel("latency (ms)")
    save(fig, args.outdir, "latency.png", written)

    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
