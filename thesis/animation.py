"""The platform moving: an animation of each pose as the emulated boards drive the legs.

While the program runs, `ThesisRun.reply(sample_cycles=...)` notes the six leg
lengths and registers in emulated time (`sample_period`: every two encoder
pulses, at most a quarter of a second apart). Each frame shows those lengths:
the legs in 3-D with the platform where forward kinematics puts it (from the
previous frame's pose, so the motion is followed continuously), the commanded
pose as a ghost, and the lengths as bars with the registers' targets; when no
pose has the lengths (the printed listing, once leg Ad is left behind), the
legs point at the ghost's joints, as long as they really are. The last frames
hold the end state under a title that says whether the pose was reached and,
if not, why.

Frames are chosen evenly in emulated time over the part of the reply where the
legs move (at most MOVE_FRAMES), so a long move and a short one take about the
same time on screen; the title gives the emulated time. A .gif is written with
Pillow; an .mp4 with imageio and imageio-ffmpeg (`pip install 'aim65-robot[video]'`).
"""
from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from peripherals import kinematics
from peripherals.leg import MIN_LENGTH_IN
from peripherals.robot import CLOCK_HZ, cycles_per_turn

MOVE_FRAMES = 30                # frames of motion per pose, at most
HOLD_FRAMES = 10                # frames holding the end state
FPS = 10
FRAME_SIZE_IN = (9.6, 5.44)     # 960 x 544 pixels: both divisible by 16, as video encoders like
DPI = 100
MIN_SAMPLE_CYCLES = 2_000
MAX_SAMPLE_CYCLES = 250_000
FORMATS = (".gif", ".mp4")


class AnimationError(ValueError):
    pass


def sample_period(pps: float) -> int:
    """Cycles between two samples of the legs: two encoder pulses, within 2 ms .. 250 ms."""
    return int(min(MAX_SAMPLE_CYCLES, max(MIN_SAMPLE_CYCLES, 2 * cycles_per_turn(pps))))


def check_format(path: str) -> str:
    """The file's format (.gif or .mp4), or AnimationError saying what is possible."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise AnimationError("the animation is a .gif (or an .mp4 where imageio-ffmpeg is installed)")
    if suffix == ".mp4":
        try:
            import imageio  # noqa: F401
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise AnimationError("an .mp4 needs imageio and imageio-ffmpeg: pip install 'aim65-robot[video]' "
                                 "(or write a .gif)") from None
    return suffix


# -- frames -------------------------------------------------------------------------

def _moving_span(samples) -> tuple[int, int]:
    """The indexes of the first and last sample of the motion (legs or registers changing)."""
    first, last = 0, len(samples) - 1
    changes = [i for i in range(1, len(samples))
               if samples[i][1] != samples[i - 1][1] or samples[i][2] != samples[i - 1][2]]
    if changes:
        first, last = max(0, changes[0] - 1), changes[-1]
    return first, last


def frame_samples(samples, frames: int = MOVE_FRAMES) -> list:
    """The samples shown: evenly spaced in emulated time over the motion, the last one included."""
    if not samples:
        return []
    first, last = _moving_span(samples)
    span = samples[first:last + 1]
    if len(span) <= frames:
        return list(span)
    times = np.array([s[0] for s in span], float)
    wanted = np.linspace(times[0], times[-1], frames)
    picks = sorted({int(np.searchsorted(times, t, side="right") - 1) for t in wanted} | {len(span) - 1})
    return [span[i] for i in picks]


def _reached(lengths, start):
    try:
        return tuple(float(v) for v in kinematics.forward_kinematics(lengths, start=start))
    except kinematics.ForwardKinematicsError:
        return None


def pose_frames(outcome) -> list[dict]:
    """The frames of one pose: time, lengths, registers, reached pose (or None), final or not."""
    samples = list(outcome.samples) or [(0, outcome.report["lengths_in"], outcome.report["registers"])]
    final = samples[-1]
    if final[1] != outcome.report["lengths_in"]:
        samples.append((final[0], outcome.report["lengths_in"], outcome.report["registers"]))
    chosen = frame_samples(samples)
    t0 = samples[0][0]
    frames = []
    start = outcome.pose
    for cycle, lengths, registers in chosen:
        reached = _reached(lengths, start)
        if reached is not None:
            start = reached
        frames.append({"time_s": (cycle - t0) / CLOCK_HZ, "lengths": lengths, "registers": registers,
                       "reached": reached, "final": False})
    end = dict(frames[-1])
    end["reached"] = outcome.reached
    end["final"] = True
    frames[-1] = end
    return frames + [end] * HOLD_FRAMES


# -- drawing ---------------------------------------------------------------------------

class _Frame:
    """The figure of one pose. The still parts are drawn once; each frame restores them and draws
    only the moving artists over them (blitting), so a frame costs little more than its legs."""

    def __init__(self, plt, outcome) -> None:
        from thesis.picture import LEG_COLOURS, LISTING_TITLES, Scene, draw_bars

        self.outcome = outcome
        self.fig = plt.figure(figsize=FRAME_SIZE_IN, dpi=DPI)
        ax = self.fig.add_axes((0.0, 0.0, 0.6, 0.86), projection="3d")
        self.scene = Scene(ax, outcome.pose, ticks=False, moving_labels=False)
        self.bars = self.fig.add_axes((0.66, 0.17, 0.31, 0.58))
        marks = draw_bars(self.bars, [MIN_LENGTH_IN] * 6, outcome.reference_in, "leg lengths (in)",
                          legend=False)
        self.rects = list(self.bars.patches)[-6:]
        self.values = list(self.bars.texts)[-6:]
        self.targets = self.bars.scatter([MIN_LENGTH_IN] * 6, range(6), marker="v", s=45, color=LEG_COLOURS,
                                         edgecolors="black", linewidths=0.6, zorder=4,
                                         label="the register's target length")
        self.bars.legend(handles=[marks, self.targets], loc="upper center", fontsize=8, frameon=False,
                         bbox_to_anchor=(0.45, -0.07))
        heading = LISTING_TITLES.get(outcome.listing, outcome.listing) + \
            ": pose " + ",".join(f"{v:g}" for v in outcome.pose)
        self.fig.text(0.01, 0.985, heading, ha="left", va="top", fontsize=11, fontweight="bold")
        self.title = self.fig.text(0.01, 0.94, "", ha="left", va="top", fontsize=9.5)
        self.clock = self.fig.text(0.66, 0.83, "", fontsize=9)
        self.moving = (self.scene.moving_artists() + self.rects + self.values
                       + [marks, self.targets, self.title, self.clock])
        for artist in self.moving:
            artist.set_animated(True)
        self.fig.canvas.draw()
        self.background = self.fig.canvas.copy_from_bbox(self.fig.bbox)

    def draw(self, frame: dict) -> np.ndarray:
        from thesis.diagnosis import headline

        lengths = np.asarray(frame["lengths"], float)
        self.scene.show(lengths, frame["reached"])
        for rect, text, value in zip(self.rects, self.values, lengths):
            rect.set_width(value - MIN_LENGTH_IN + 0.05)
            text.set_text(f"{value:.3f}")
        targets = (np.asarray(frame["registers"], float) + 496) / 32
        self.targets.set_offsets(np.column_stack([targets, np.arange(6)]))
        if frame["final"]:
            state = headline(self.outcome)
        elif frame["reached"] is None:
            state = "legs moving: no pose has these lengths (each leg points at its joint of the ghost)"
        else:
            state = "legs moving"
        self.title.set_text("\n".join(textwrap.wrap(state, 118)[:3]))
        moving = sum(1 for k in range(6) if abs(targets[k] - lengths[k]) > 1e-9)
        self.clock.set_text(f"t = {frame['time_s']:6.2f} s emulated, {moving} leg(s) moving")
        canvas = self.fig.canvas
        canvas.restore_region(self.background)
        for artist in self.moving:
            if hasattr(artist, "do_3d_projection"):
                artist.do_3d_projection()
            if artist.get_visible():
                self.fig.draw_artist(artist)
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()

    def close(self, plt) -> None:
        plt.close(self.fig)


def render(outcomes) -> list[np.ndarray]:
    """Every frame of every pose, as RGB arrays (height x width x 3)."""
    from thesis.picture import require_matplotlib
    plt = require_matplotlib("--animate")
    images = []
    for outcome in outcomes:
        figure = _Frame(plt, outcome)
        last = None
        for frame in pose_frames(outcome):
            if frame is last:            # a held frame: the same picture again
                images.append(images[-1])
                continue
            images.append(figure.draw(frame))
            last = frame
        figure.close(plt)
    return images


def animate(outcomes, path: str, fps: int = FPS) -> int:
    """Write the animation of the outcomes to path (.gif or .mp4); the number of frames."""
    suffix = check_format(path)
    images = render(outcomes)
    if suffix == ".gif":
        from PIL import Image
        # one palette for all frames (from the first and last), so unchanged pixels stay unchanged
        sample = np.concatenate([images[0], images[-1]], axis=0)
        palette = Image.fromarray(sample).quantize(colors=96, method=Image.Quantize.MEDIANCUT)
        frames = [Image.fromarray(a).quantize(palette=palette, dither=Image.Dither.NONE) for a in images]
        frames[0].save(path, save_all=True, append_images=frames[1:], duration=int(1000 / fps), loop=0,
                       optimize=False)
    else:
        import imageio.v2 as imageio
        with imageio.get_writer(path, fps=fps, codec="libx264", quality=7, macro_block_size=16) as writer:
            for a in images:
                writer.append_data(a)
    return len(images)
