"""What `sspr bench`, `sspr tune` and `sspr hardcases` share: a run that Ctrl-C stops at a safe
point, its progress bar, the Markdown of its report, the look of its plots and its files.

A run's data is a dict that each tool fills; this module reads its "title", "device", "clock",
"date", "command" and "partial" keys. "partial" is None for a finished run, else what was done
before Ctrl-C: the report says so at its top, and the CLI exits with status 130.
"""

from __future__ import annotations

import datetime
import json
import signal
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter
from tqdm import tqdm

from ..errors import Interrupted
from ..output import write_outputs

REPORT = "report.md"
RECORD = "results.json"


class Interruption:
    """While it is entered, the first Ctrl-C only asks the run to stop (`requested`), which it
    does at its next safe point (between two measurements), so that what it finished can still
    be written; a second Ctrl-C stops it at once."""

    def __init__(self):
        self.requested = False
        self._previous = None

    def __enter__(self) -> Interruption:
        self._previous = signal.signal(signal.SIGINT, self._handle)
        return self

    def _handle(self, signum, frame):
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True

    def __exit__(self, *exception):
        signal.signal(signal.SIGINT, self._previous)


def progress(total: int, description: str) -> tqdm:
    """A progress bar on stderr, shown only on a terminal."""
    return tqdm(total=total, desc=description, unit="step", leave=False, disable=None)


def run_data(title: str, device: dict, clock: str, command: str) -> dict:
    """The keys every report starts from."""
    return {"title": title, "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
            "command": command, "device": device, "clock": clock, "partial": None}


def table_number(value, digits: int = 3) -> str:
    """A number for a table: `digits` decimals (none from 1000 up), "-" for none."""
    if value is None:
        return "-"
    return f"{value:.{digits}f}" if abs(value) < 1000 else f"{value:.0f}"


def markdown_table(header: Iterable[str], rows: Iterable[Iterable], numeric_from: int | None = None) -> list[str]:
    """A Markdown table; the columns from `numeric_from` on are right-aligned. A `|` in a cell (a
    scene's path) is escaped, so that it does not end the cell."""
    header = list(header)
    align = ["---:" if numeric_from is not None and i >= numeric_from else "---" for i in range(len(header))]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(str(cell).replace("|", "\\|") for cell in row) + " |" for row in rows]
    return lines + [""]


def beyond_cell(scores: dict, share: str = "share") -> str:
    """The fraction of a frame's available pixels beyond the samples, and (in brackets) the `share`
    of the squared error there (metrics: `scores` are a frame's metrics)."""
    beyond = scores["samples"]["beyond"]
    fraction = beyond["pixels"] / scores["available_pixels"] if scores["available_pixels"] else None
    return f"{table_number(fraction, 3)} ({table_number(beyond[share], 2)})"


def vector_cell(values) -> str:
    """A camera's position or target in a table."""
    return ", ".join(f"{value:.2f}" for value in values)


def header_lines(data: dict, facts: Iterable[str] = ()) -> list[str]:
    """The report's title, the partial notice when there is one, the device, the clock, the
    tool's own facts, and when and how it was made."""
    device = data["device"]
    lines = [f"# {data['title']}", ""]
    if data["partial"]:
        lines += [f"**Partial: {data['partial']}.** Ctrl-C stopped the run; what follows is what it finished.", ""]
    lines += [f"- Device: {device['GL_RENDERER']} ({device['GL_VERSION']})", f"- Clock: {data['clock']}"]
    lines += [f"- {fact}" for fact in facts]
    return lines + [f"- {data['date']}, `{data['command']}`", ""]


def style_axes(axes, x_log: bool = False, y_log: bool = False, xlabel: str = "", ylabel: str = "",
               title: str = "") -> None:
    """A log axis only where the plotted data have a positive value (a run where every time or
    error is 0, as on a 1x1 frame, keeps a linear one)."""
    x_positive, y_positive = _has_positive(axes)
    if x_log and x_positive:
        axes.set_xscale("log")
        axes.xaxis.set_minor_formatter(NullFormatter())
    if y_log and y_positive:
        axes.set_yscale("log")
    axes.set_xlabel(xlabel, fontsize=8)
    axes.set_ylabel(ylabel, fontsize=8)
    if title:
        axes.set_title(title, fontsize=9)
    axes.grid(True, which="both", alpha=0.3)


def device_caption(data: dict) -> str:
    return f"{data['device']['GL_RENDERER']}; {data['clock']}"


def save_figure(figure: Figure, path: Path, dpi: int = 100) -> None:
    figure.savefig(path, format="png", dpi=dpi)


def write_report(directory: Path, data: dict, markdown: str, figures: dict[str, Callable[[Path], None]],
                 owned: Iterable[str], extra: dict[str, Callable[[Path], None]] | None = None,
                 record: tuple[str, dict] | None = None) -> None:
    """Write report.md, the record (results.json holding the data, unless `record` names another
    file and what it holds), the figures and `extra` whole, and remove what an earlier run left
    of `owned` that this one does not write; then, for a partial run, raise Interrupted to end
    with status 130."""
    record_name, record_data = record or (RECORD, data)
    outputs = {
        REPORT: lambda path: path.write_text(markdown, encoding="utf-8"),
        record_name: lambda path: path.write_text(json.dumps(record_data, indent=2) + "\n"),
        **figures, **(extra or {}),
    }
    write_outputs(directory, outputs, owned=owned)
    if data["partial"]:
        raise Interrupted(f"{data['partial']}; wrote a partial report to {directory}")


def _has_positive(axes) -> tuple[bool, bool]:
    """Whether the lines and scatters drawn on `axes` have a positive x, and a positive y."""
    points = [line.get_xydata() for line in axes.get_lines()]
    points += [collection.get_offsets() for collection in axes.collections]
    points = [np.asarray(xy, float).reshape(-1, 2) for xy in points if len(xy)]
    if not points:
        return False, False
    xy = np.concatenate(points)
    return bool((xy[:, 0] > 0).any()), bool((xy[:, 1] > 0).any())
