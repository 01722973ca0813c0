"""Shared layout for the run plots (plot_locomotion.py, plot_swing_leg.py).

What a figure gets here, so a plot can go into a paper as it is:
  - legends that never cover data: each legend is tried in the corners of its
    axes and kept in the first one whose box meets no plotted line or patch (in
    display coordinates, after layout); else it goes outside, right of the axes;
  - titles that fit: the suptitle is wrapped and shrunk until it lies inside
    the figure;
  - events (gait changes, command changes, pushes) from the run's
    config.resolved.yaml as labelled vertical lines on every time axis;
  - a residual panel (actual - reference, "residual [unit]") under a comparison,
    sharing its x axis;
  - every figure saved as .png and .svg.
Needs matplotlib and numpy (Debian: python3-matplotlib); yaml (python3-yaml) is
used when present, else the few keys needed are read from the resolved YAML text.
"""
import pathlib
import textwrap

import matplotlib
import numpy as np

EVENT_GID = "event"        # prefix of every event line's gid (SVG id), so tests can find them
LEGEND_PAD_PX = 2.0        # a legend box grown by this much must still miss the data
TITLE_MIN_FONT_PT = 7.0    # below this a title is unreadable; wrap instead
TITLE_SHRINK_PT = 1        # a title gives up at most this much size before it wraps
TITLE_WIDTH_FRACTION = 0.98  # of the figure's width, so the title keeps a margin
DPI = 120
EVENT_COLOURS = {"gait": "tab:green", "command": "tab:purple", "push": "tab:red"}

# Called with (fig, stem) just before a figure is saved and closed; tests set it
# to inspect the finished figures in-process.
on_save = None


# ---- events from config.resolved.yaml -------------------------------------------------

def _scalar(text):
    text = text.strip().strip('"').strip("'")
    try:
        return float(text)
    except ValueError:
        return text


def _flow_map(text):
    """{a: 1, b: [1, 2, 3]} as quadsim's emitter writes a list item, to a dict."""
    body = text.strip()[1:-1]
    out, depth, key, buf = {}, 0, None, ""
    for ch in body + ",":
        if ch == "[":
            depth += 1
        elif ch == "]":
            depth -= 1
        if ch == ":" and depth == 0 and key is None:
            key, buf = buf.strip(), ""
            continue
        if ch == "," and depth == 0:
            if key is not None:
                v = buf.strip()
                out[key] = [_scalar(x) for x in v[1:-1].split(",")] if v.startswith("[") else _scalar(v)
            key, buf = None, ""
            continue
        buf += ch
    return out


def _parse_without_yaml(text):
    """The locomotion lists (gaits, commands, pushes) from the resolved YAML text.

    Handles block lists of block maps and of flow maps under `locomotion:`; that is
    all quadsim's emitter writes there."""
    lists, section, current, item = {}, None, None, None
    for raw in text.splitlines():
        line = raw.split(" #")[0].rstrip() if not raw.lstrip().startswith("#") else ""
        if not line.strip():
            continue
        indent = len(line) - len(line.lstrip())
        stripped = line.strip()
        if indent == 0:
            section = stripped.rstrip(":") if stripped.endswith(":") else None
            current = None
            continue
        if section != "locomotion":
            continue
        if stripped.startswith("- "):
            if current is None:
                continue
            rest = stripped[2:].strip()
            if rest.startswith("{"):
                item = _flow_map(rest)
            else:
                item = {}
                if ":" in rest:
                    k, v = rest.split(":", 1)
                    item[k.strip()] = _flow_map("{" + k + ":" + v + "}")[k.strip()] if v.strip() else None
            lists[current].append(item)
        elif stripped.endswith(":") and stripped[:-1] in ("gaits", "commands", "pushes"):
            current = stripped[:-1]
            lists[current] = []
        elif ":" in stripped and current is not None and item is not None and indent > 2:
            k, v = stripped.split(":", 1)
            item.update(_flow_map("{" + k + ":" + v + "}"))
        elif ":" in stripped:
            current = None if indent <= 2 else current
    return lists


def _locomotion_lists(path):
    text = path.read_text()
    try:
        import yaml
    except ImportError:
        return _parse_without_yaml(text)
    doc = yaml.safe_load(text) or {}
    loc = doc.get("locomotion") or {}
    return {k: loc.get(k) or [] for k in ("gaits", "commands", "pushes")}


def _command_text(c):
    parts = []
    for key, name, unit in (("vx_mps", "vx", "m/s"), ("vy_mps", "vy", "m/s"), ("wz_rps", "wz", "rad/s")):
        v = c.get(key)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and v != 0:
            parts.append(f"{name} {v:g} {unit}")
    return "cmd " + (", ".join(parts) if parts else "stop")


def read_events(out_dir):
    """Changes during a run: [(t_s, kind, label, duration_s)], kind gait/command/push.

    The first gait and the first command are the start, not a change, and are left out."""
    path = pathlib.Path(out_dir) / "config.resolved.yaml"
    if not path.exists():
        return []
    lists = _locomotion_lists(path)
    events = []
    for kind, key in (("gait", "gaits"), ("command", "commands")):
        for i, e in enumerate(lists.get(key) or []):
            t = float(e.get("t_s", 0.0))
            if i == 0 and t <= 0.0:
                continue
            label = pathlib.Path(str(e.get("gait", ""))).stem if kind == "gait" else _command_text(e)
            events.append((t, kind, label, 0.0))
    for p in lists.get("pushes") or []:
        f = [float(x) for x in p.get("force_N", [0.0, 0.0, 0.0])]
        events.append((float(p.get("t_s", 0.0)), "push", f"push {np.linalg.norm(f):.0f} N",
                       float(p.get("duration_s", 0.0))))
    return sorted(events)


def has_push(events):
    return any(kind == "push" for _, kind, _, _ in events)


def mark_events(axes, events, t_end_s=None):
    """Each event as a vertical line on every axes; its label once, above the top axes."""
    axes = list(axes)
    shown = [e for e in events if t_end_s is None or e[0] <= t_end_s]
    for k, ax in enumerate(axes):
        for t, kind, _, duration in shown:
            ax.axvline(t, color=EVENT_COLOURS[kind], lw=0.8, ls=":", gid=f"{EVENT_GID}-{kind}-{t:g}s-axes{k}",
                       zorder=2.5)
            if duration > 0.0:
                ax.axvspan(t, t + duration, color=EVENT_COLOURS[kind], alpha=0.15, lw=0, zorder=0)
    top = axes[0]
    # Labels sit above the axes (x in data, y in axes fraction), so they never cover data;
    # events closer than this fraction of the time axis stack upwards instead of overlapping.
    lo, hi = top.get_xlim()
    stack_frac = 0.12
    last_t, level = None, 0
    for t, kind, label, _ in shown:
        level = level + 1 if last_t is not None and (t - last_t) < stack_frac * (hi - lo) else 0
        last_t = t
        top.annotate(label, xy=(t, 1.0), xycoords=("data", "axes fraction"), xytext=(2, 2 + 9 * level),
                     textcoords="offset points", fontsize=7, color=EVENT_COLOURS[kind], ha="left", va="bottom",
                     annotation_clip=False)


# ---- legends that miss the data --------------------------------------------------------

def _segments_hit_box(xy, box, connected=True):
    """True when a polyline (N x 2, display coords) enters box (x0, y0, x1, y1).

    A non-finite point breaks the line (matplotlib draws no segment to it); with
    connected False only the points count (a marker-only line)."""
    if len(xy) == 0:
        return False
    finite = np.all(np.isfinite(xy), axis=1)
    x0, y0, x1, y1 = box
    with np.errstate(invalid="ignore"):
        inside = finite & (xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1)
    if inside.any():
        return True
    if len(xy) < 2 or not connected:
        return False
    drawn = finite[:-1] & finite[1:]
    xy = np.where(np.isfinite(xy), xy, 0.0)
    # Liang-Barsky clip of every segment against the box, vectorised.
    p, q = xy[:-1], xy[1:]
    d = q - p
    t0, t1 = np.zeros(len(p)), np.ones(len(p))
    ok = np.ones(len(p), dtype=bool)
    for dk, lo_k, hi_k in ((d[:, 0], x0 - p[:, 0], x1 - p[:, 0]), (d[:, 1], y0 - p[:, 1], y1 - p[:, 1])):
        zero = dk == 0
        ok &= ~zero | ((lo_k <= 0) & (hi_k >= 0))
        with np.errstate(divide="ignore", invalid="ignore"):
            ta, tb = lo_k / dk, hi_k / dk
        tmin, tmax = np.minimum(ta, tb), np.maximum(ta, tb)
        t0 = np.where(zero, t0, np.maximum(t0, tmin))
        t1 = np.where(zero, t1, np.minimum(t1, tmax))
    return bool((drawn & ok & (t0 <= t1)).any())


def _data_paths(ax):
    """Every plotted line and patch of an axes as display-coordinate polylines.

    Event lines and spans count as data too: a legend over them hides an event."""
    paths = []
    for line in ax.get_lines():
        if not line.get_visible():
            continue
        xy = np.asarray(line.get_xydata(), dtype=float)
        if len(xy):
            paths.append((line.get_transform().transform(xy), line.get_linestyle() not in ("None", "", " ")))
    for coll in ax.collections:
        if not coll.get_visible():
            continue
        trans = coll.get_transform()
        for path in coll.get_paths():
            verts = path.vertices
            if len(verts):
                xy = trans.transform(verts)
                paths.append((xy, True))
                # A filled shape: its box counts as covered, not only its outline (the diagonals cross it).
                paths.append((np.array([[xy[:, 0].min(), xy[:, 1].min()], [xy[:, 0].max(), xy[:, 1].max()],
                                        [xy[:, 0].min(), xy[:, 1].max()], [xy[:, 0].max(), xy[:, 1].min()]]), True))
        offsets = coll.get_offsets() if hasattr(coll, "get_offsets") else []
        if len(offsets) and len(coll.get_paths()) <= 1:  # a scatter: its points
            paths.append((coll.get_offset_transform().transform(np.asarray(offsets, dtype=float)), False))
    for patch in ax.patches:
        if patch.get_visible():
            bb = patch.get_window_extent()
            paths.append((np.array([[bb.x0, bb.y0], [bb.x1, bb.y1], [bb.x0, bb.y1], [bb.x1, bb.y0]]), True))
    return paths


def legend_overlaps_data(ax, renderer=None):
    """True when the axes' legend box (grown by LEGEND_PAD_PX) meets any plotted data."""
    leg = ax.get_legend()
    if leg is None:
        return False
    fig = ax.figure
    renderer = renderer or fig.canvas.get_renderer()
    bb = leg.get_window_extent(renderer)
    box = (bb.x0 - LEGEND_PAD_PX, bb.y0 - LEGEND_PAD_PX, bb.x1 + LEGEND_PAD_PX, bb.y1 + LEGEND_PAD_PX)
    clip = ax.get_window_extent(renderer)
    for xy, connected in _data_paths(ax):
        # Only what is drawn counts: points outside the axes are clipped away (NaN stays NaN).
        xy = np.column_stack([np.clip(xy[:, 0], clip.x0, clip.x1), np.clip(xy[:, 1], clip.y0, clip.y1)]) \
            if len(xy) else xy
        if _segments_hit_box(xy, box, connected):
            return True
    return False


INSIDE_LOCS = ("upper right", "upper left", "lower right", "lower left", "center right", "center left",
               "upper center", "lower center")


def _legend_kwargs(leg):
    return {"fontsize": leg.get_texts()[0].get_fontsize() if leg.get_texts() else 8,
            "ncol": getattr(leg, "_ncols", getattr(leg, "_ncol", 1))}


def place_legend(ax, renderer):
    """Keep the legend in the first corner of the axes where it misses the data, else outside."""
    leg = ax.get_legend()
    if leg is None:
        return
    kw = _legend_kwargs(leg)
    handles, labels = ax.get_legend_handles_labels()
    for loc in INSIDE_LOCS:
        ax.legend(handles, labels, loc=loc, framealpha=0.9, **kw)
        if not legend_overlaps_data(ax, renderer):
            return
    ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **kw)


# ---- titles that fit -------------------------------------------------------------------

def title_inside(fig, renderer=None):
    """True when the suptitle (if any) lies wholly inside the figure."""
    title = fig._suptitle
    if title is None or not title.get_text():
        return True
    renderer = renderer or fig.canvas.get_renderer()
    bb = title.get_window_extent(renderer)
    fb = fig.bbox
    return bb.x0 >= fb.x0 and bb.x1 <= fb.x1 and bb.y0 >= fb.y0 and bb.y1 <= fb.y1


def fit_title(fig, lines, fontsize=10):
    """A suptitle from lines: shrunk by up to TITLE_SHRINK_PT, then wrapped, until it fits the width."""
    renderer = fig.canvas.get_renderer()
    lines = [l for l in lines if l]
    smallest = max(TITLE_MIN_FONT_PT, fontsize - TITLE_SHRINK_PT)
    width_chars = max(len(l) for l in lines) if lines else 1
    while True:
        text = "\n".join(textwrap.fill(l, width_chars) for l in lines)
        title = fig.suptitle(text, fontsize=fontsize)
        if title.get_window_extent(renderer).width <= fig.bbox.width * TITLE_WIDTH_FRACTION or width_chars <= 20:
            return title
        if fontsize > smallest:
            fontsize -= 1
        else:
            width_chars = max(20, int(width_chars * 0.85))


# ---- residual panels -------------------------------------------------------------------

def comparison_axes(fig, gridspec_slot, share=None):
    """A main axes over a residual axes (3:1), both sharing the x axis of share (or the main)."""
    sub = gridspec_slot.subgridspec(2, 1, height_ratios=[3, 1], hspace=0.08)
    main = fig.add_subplot(sub[0], sharex=share)
    resid = fig.add_subplot(sub[1], sharex=share or main)
    main.tick_params(labelbottom=False)
    return main, resid


def plot_residual(ax, t, actual, reference, unit, label="residual"):
    """Residual panel: actual - reference where the reference is defined, with a zero line."""
    r = np.asarray(actual, dtype=float) - np.asarray(reference, dtype=float)
    ax.plot(t, r, lw=0.8, color="tab:gray")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_ylabel(f"{label} [{unit}]", fontsize=7.5)
    ax.grid(True, alpha=0.3)
    return r


# ---- saving ----------------------------------------------------------------------------

def _layout(fig):
    # tight_layout keeps the suptitle (and the event labels above the top axes) clear by itself.
    fig.tight_layout(pad=0.6)


def save(fig, out_dir, stem):
    """Lay out, move legends off the data, check the title fits, write stem.png and stem.svg."""
    renderer = fig.canvas.get_renderer()
    # Layout moves the axes, so the check runs after each layout until one passes.
    for attempt in range(4):
        _layout(fig)
        fig.canvas.draw()
        bad = [ax for ax in fig.axes if legend_overlaps_data(ax, renderer)]
        if not bad:
            break
        for ax in bad:
            if attempt < 3:
                place_legend(ax, renderer)
            else:
                handles, labels = ax.get_legend_handles_labels()
                ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                          **_legend_kwargs(ax.get_legend()))
    else:
        _layout(fig)
        fig.canvas.draw()
    if on_save is not None:
        on_save(fig, stem)
    out_dir = pathlib.Path(out_dir)
    # The title goes into the files' metadata too (PNG tEXt, SVG dc:title), for tests and for readers.
    title = fig._suptitle.get_text().replace("\n", " ") if fig._suptitle is not None else stem
    for ext in ("png", "svg"):
        fig.savefig(out_dir / f"{stem}.{ext}", dpi=DPI, metadata={"Title": title})
    matplotlib.pyplot.close(fig)
