"""A run's progress display: a tqdm bar on a terminal, else one line on stderr every few seconds."""

from __future__ import annotations

import shutil
import sys
import time

from qdframe.runs.status import budget_progress, format_duration


def progress_display(recipe: dict, generation: int, evaluations: int, enabled: bool):
    """The run's progress display: a tqdm bar on a terminal, progress lines on stderr otherwise,
    or None when disabled."""
    if not (enabled and recipe["outputs"]["progress"]):
        return None
    if sys.stderr.isatty():
        return Bar(recipe, generation)
    return Lines(recipe, generation, evaluations, recipe["outputs"]["progress_every"])


class Bar:
    """A tqdm bar over generations."""

    def __init__(self, recipe: dict, initial: int) -> None:
        from tqdm import tqdm

        b = recipe["budget"]
        total = b["generations"] + 1 if b["generations"] is not None else None
        size = shutil.get_terminal_size((100, 20))  # a terminal may report 0 x 0, which hides tqdm
        self.bar = tqdm(total=total, initial=initial, desc=recipe["name"], unit="gen",
                        ncols=size.columns, nrows=size.lines)

    def update(self, row: dict) -> None:
        self.bar.update(1)
        self.bar.set_postfix(evals_s=f"{row['evals_per_s']:.0f}", size=row["size"],
                             coverage=f"{row['coverage']:.1%}", refresh=False)

    def close(self) -> None:
        self.bar.close()


class Lines:
    """One line on stderr at most every ``interval`` s, for logs: generation / budget, size,
    coverage, evaluations/s and the time left at this session's pace; a last line at the end
    if any was written."""

    def __init__(self, recipe: dict, generation: int, evaluations: int, interval: float) -> None:
        self.name, self.budget, self.interval = recipe["name"], recipe["budget"], interval
        self.counts = (recipe.get("evaluation") or {}).get("budget_counts", "offspring")
        self.start = self.last = time.monotonic()
        self.first_generation, self.first_evaluations = generation, evaluations
        self.row: dict | None = None
        self.written = 0

    def update(self, row: dict) -> None:
        self.row = row
        now = time.monotonic()
        if now - self.last >= self.interval:
            self.last = now
            self.write(now)

    def write(self, now: float) -> None:
        row = self.row
        done, total, unit = budget_progress(row, self.budget, self.counts)
        made = done - (self.first_generation if unit == "generation" else self.first_evaluations)
        left = (total - done) * (now - self.start) / made if made > 0 else float("nan")
        if done >= total:
            left = 0.0
        share = done / total if total else 1.0  # a budget of 0 generations: the initial batch only
        print(f"{self.name}: {unit} {done:,}/{total:,} ({share:.0%}), {row['evaluations']:,} "
              f"evaluations, {row['size']:,} members, coverage {row['coverage']:.1%}, "
              f"{row['evals_per_s']:,.1f} evals/s, {format_duration(left)} left", file=sys.stderr, flush=True)
        self.written += 1

    def close(self) -> None:
        if self.written and self.row is not None:
            self.write(time.monotonic())
