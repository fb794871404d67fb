"""Run folders on disk: claiming one, writing it safely and reading it back.

- :mod:`~qdframe.storage.checkpoint`: atomic writes and the checkpoint file (bit-identical resume).
- :mod:`~qdframe.storage.lock`: one writer per folder.
- :mod:`~qdframe.storage.outputs`: which output folder a command may create, resume or replace.
- :mod:`~qdframe.storage.names`: folder names that stay inside their folder.
- :mod:`~qdframe.storage.results`: a finished run folder read back (archive, metrics, recipe).
"""
