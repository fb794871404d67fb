"""Running recipes: one run, a pipeline of stages, and what they report while they go.

- :mod:`~qdframe.runs.run`: start, resume, continue and extend one run.
- :mod:`~qdframe.runs.progress`: its progress bar or lines.
- :mod:`~qdframe.runs.pipeline`: stages of runs, reused when nothing they read changed.
- :mod:`~qdframe.runs.metrics`: the per-generation metrics file and the QD measures.
- :mod:`~qdframe.runs.status`: what a folder holds and how far its runs got.
- :mod:`~qdframe.runs.interrupts`: a Ctrl-C (SIGINT) that is never lost: the run stops at its next generation, resumable.
"""
